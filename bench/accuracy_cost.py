#!/usr/bin/python3
"""Accuracy against cost of every integrator on every system: runs lagrangian_sim_accuracy_cost (bench/accuracy_cost.cpp)
and draws, per system, the trajectory error over 10 s and the energy error over the long run against the wall time per
simulated second, log-log, into docs/images/accuracy_cost.png (or OUT.png); prints the figures as a Markdown table.

    /usr/bin/python3 bench/accuracy_cost.py [LONG_RUN_SECONDS] [OUT.png]     (devel space sourced; default 1000 s)

Not a test: a few minutes of work, mostly the variational integrator's small steps over the long run.
"""
import csv
import io
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"cvode_adams": ("C0", "o", "CVODE Adams (tol 1e-6 .. 1e-12)"),
         "cvode_bdf": ("C1", "s", "CVODE BDF (tol 1e-6 .. 1e-12)"),
         "rk4": ("C2", "^", "RK4 (h 1e-2 .. 3e-4)"),
         "variational2": ("C3", "D", "variational, order 2: midpoint (h 1e-2 .. 3e-4)"),
         "variational4": ("C4", "v", "variational, order 4: Gauss-Legendre (h 1e-2 .. 1e-3)"),
         "variational6": ("C5", "P", "variational, order 6 (h 1e-2 .. 2.5e-3)"),
         "variational8": ("C6", "X", "variational, order 8 (h 1e-2, 5e-3)")}


def main():
    long_run = sys.argv[1] if len(sys.argv) > 1 else "1000"
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/images/accuracy_cost.png"
    exe = subprocess.run(["catkin_find", "--without-underlays", "--libexec", "lagrangian_sim"], capture_output=True,
                         text=True, check=True).stdout.split()[0] + "/lagrangian_sim_accuracy_cost"
    rows = list(csv.DictReader(io.StringIO(subprocess.run([exe, long_run], capture_output=True, text=True,
                                                          check=True).stdout)))
    systems = list(dict.fromkeys(r["system"] for r in rows))
    fig, axes = plt.subplots(2, len(systems), figsize=(5 * len(systems), 8))
    for col, system in enumerate(systems):
        for integrator, (color, marker, label) in STYLE.items():
            mine = [r for r in rows if r["system"] == system and r["integrator"] == integrator]
            cost = [float(r["wall_per_simulated_s"]) * 1e3 for r in mine]
            for row, key in enumerate(("trajectory_error", "energy_error")):
                values = [max(float(r[key]), 1e-16) for r in mine]
                axes[row][col].loglog(cost, values, marker=marker, color=color, label=label)
        axes[0][col].set_title(system)
        axes[0][col].set_ylabel("max |q - q_ref| over 10 s")
        axes[1][col].set_ylabel("max |E - E0| over %s s (J)" % long_run)
        for row in (0, 1):
            axes[row][col].set_xlabel("wall ms per simulated s")
            axes[row][col].grid(alpha=0.3, which="both")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Accuracy against cost, output every 10 ms (reference: CVODE Adams at 1e-14; floor 1e-16)")
    fig.tight_layout()
    fig.savefig(out, dpi=70)
    print("| system | integrator | setting | trajectory error (10 s) | energy error (%s s, J) | wall ms per simulated s |"
          % long_run)
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %s | %s | %s | %.3g |" % (r["system"], r["integrator"], r["setting"], r["trajectory_error"],
                                                    r["energy_error"], float(r["wall_per_simulated_s"]) * 1e3))
    print("wrote %s" % out, file=sys.stderr)


if __name__ == "__main__":
    main()
