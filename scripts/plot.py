#!/usr/bin/python3
"""Energy, coordinate and constraint-force plots of one run of a system (called by scripts/plot, which makes sure the
build and matplotlib are there).

    scripts/plot SYSTEM|FILE.yaml [SECONDS] [OUT.png] [--formulation minimal|constrained]

SYSTEM is a built-in system; FILE.yaml a system file (lagrangian_node runs it). Runs the node on its own master and
its own /clock at 10x real time, pushes it with a known force from about t = 1 s to t = 2 s (a file's: 0.5 in the
unit of its first coordinate's generalised force, on generalized_force), records `energy` and `joint_states`, and writes a PNG: T, U, E = T + U and the input work W
against time (E - W stays at E(0): the work-energy balance), each coordinate against time, and, for a system with
constraints, the constraint forces of `constraint_forces` (the rod's tension and the rail's normal force, the rope's
tension) against time. --formulation constrained runs the node in the constrained formulation (IDA).

Not as fast as possible: at real_time_factor 0 the node outruns a Python recorder (it keeps about 1 % of the
samples) and moves ~10 simulated seconds during one service call, so a push could not be placed. At 10x every sample
arrives; the integration is the same (simulated time only), and the shaded push interval is the one the node
actually applied, read from the effort in joint_states.
"""
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

PORT = 11398
os.environ["ROS_MASTER_URI"] = "http://localhost:%d" % PORT

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rospy  # noqa: E402
from geometry_msgs.msg import Vector3  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64, Float64MultiArray  # noqa: E402
from std_srvs.srv import Empty, SetBool  # noqa: E402

from lagrangian_sim.msg import ConstraintForces, Energy  # noqa: E402
from lagrangian_sim.srv import GetEquations  # noqa: E402

TITLES = {"cart_pendulum": "Pendulum on a cart", "spring_pendulum": "Spring pendulum",
          "atwood_machine": "Atwood's machine"}
UNITS = {"x": "m", "theta": "rad", "r": "m", "z": "m"}
# The push, from t = 1 s to 2 s: its message, and a description for the legend.
PUSH = {"cart_pendulum": (Float64, Float64(data=0.5), "0.5 N on the cart along +x"),
        "spring_pendulum": (Vector3, Vector3(x=2.0, y=0.0, z=0.0), "2 N on the bead along +x"),
        "atwood_machine": (Float64, Float64(data=0.5), "0.5 N down on mass 1")}


# The constraints each system keeps in its constrained formulation, as constraint_forces names them; the plumb lines
# of Atwood's machine carry no force and are left out of the plot.
CONSTRAINTS = {"cart_pendulum": ["rail", "rod"], "spring_pendulum": [], "atwood_machine": ["rope"]}
FORCE_LABELS = {"rail": "rail: normal force on the cart", "rod": "rod: tension (+ pulling the bob to the pivot)",
                "rope": "rope: tension"}


def file_name(path):
    """A system file's top-level `name:`, or its base name."""
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("name:"):
                return line.split(":", 1)[1].split("#")[0].strip().strip("'\"")
    return os.path.splitext(os.path.basename(path))[0]


def main():
    args = list(sys.argv[1:])
    formulation = "minimal"
    if "--formulation" in args:
        i = args.index("--formulation")
        if i + 1 >= len(args) or args[i + 1] not in ("minimal", "constrained"):
            sys.exit("scripts/plot: --formulation takes 'minimal' or 'constrained'")
        formulation = args[i + 1]
        del args[i:i + 2]
    system = args[0] if len(args) > 0 else "cart_pendulum"
    seconds = float(args[1]) if len(args) > 1 else 10.0
    is_file = system.endswith((".yaml", ".yml"))
    if is_file:
        if not os.path.isfile(system):
            sys.exit("scripts/plot: the system file '%s' cannot be read: no such file" % system)
        system = os.path.abspath(system)
        name = file_name(system)
    elif system not in TITLES:
        sys.exit("scripts/plot: unknown system '%s'; choose one of %s, or a system file (FILE.yaml)"
                 % (system, ", ".join(TITLES)))
    else:
        name = system
    out = args[2] if len(args) > 2 else "%s_energy.png" % name
    if not seconds > 2.0:
        sys.exit("scripts/plot: SECONDS must be more than 2 (the push lasts from 1 s to 2 s)")
    libexec = subprocess.run(["catkin_find", "--without-underlays", "--libexec", "lagrangian_sim"],
                             capture_output=True, text=True, check=True).stdout.split()[0]
    core = subprocess.Popen(["rosmaster", "--core", "-p", str(PORT)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    node = None
    log = tempfile.TemporaryFile()
    try:
        time.sleep(1.5)
        rospy.init_node("plot", anonymous=True, disable_signals=True)
        command = ([os.path.join(libexec, "lagrangian_node"), "_system_file:=" + system] if is_file
                   else [os.path.join(libexec, system + "_node"), "_formulation:=" + formulation])
        node = subprocess.Popen(command + ["__ns:=/plot", "__name:=simulator", "_publish_clock:=true",
                                           "_real_time_factor:=10.0", "_publish_rate:=100.0", "_log_period:=0.0"],
                                stdout=subprocess.DEVNULL, stderr=log)
        lock = threading.Lock()
        energy, states, forces = {}, {}, {}
        recording = threading.Event()
        done = threading.Event()
        try:
            rospy.wait_for_service("/plot/get_equations", timeout=60.0)
        except rospy.ROSException:
            log.seek(0)
            sys.exit("scripts/plot: the node did not start:\n" + log.read().decode(errors="replace")[-2000:])
        equations = rospy.ServiceProxy("/plot/get_equations", GetEquations)()
        if is_file:
            coordinate = equations.coordinates[0]
            push_value = [0.5] + [0.0] * (len(equations.coordinates) - 1)
            msg_type, push, push_text = (Float64MultiArray, Float64MultiArray(data=push_value),
                                         "0.5 on %s (generalized_force)" % coordinate)
            topic = "/plot/generalized_force"
        else:
            msg_type, push, push_text = PUSH[system]
            topic = "/plot/force"
        force = rospy.Publisher(topic, msg_type, queue_size=1, tcp_nodelay=True)
        phase = [0]  # 0: before the push, 1: pushing, 2: after

        def on_energy(m):
            if recording.is_set():
                with lock:
                    energy[m.header.stamp.to_sec()] = m

        def on_forces(m):
            if recording.is_set():
                with lock:
                    forces[m.header.stamp.to_sec()] = m

        def on_state(m):
            if not recording.is_set():
                return
            t = m.header.stamp.to_sec()
            with lock:
                states[t] = m
            if phase[0] == 0 and t >= 1.0:
                phase[0] = 1
                force.publish(push)
            elif phase[0] == 1 and t >= 2.0:
                phase[0] = 2
                force.publish(Float64MultiArray(data=[0.0] * len(push.data)) if is_file else type(push)())
            elif t >= seconds:
                done.set()

        rospy.Subscriber("/plot/energy", Energy, on_energy, queue_size=100000, tcp_nodelay=True)
        rospy.Subscriber("/plot/joint_states", JointState, on_state, queue_size=100000, tcp_nodelay=True)
        rospy.Subscriber("/plot/constraint_forces", ConstraintForces, on_forces, queue_size=100000, tcp_nodelay=True)
        rospy.wait_for_service("/plot/pause", timeout=10.0)
        pause = rospy.ServiceProxy("/plot/pause", SetBool)
        reset = rospy.ServiceProxy("/plot/reset", Empty)
        rospy.wait_for_message("/plot/joint_states", JointState, timeout=10.0)
        while force.get_num_connections() == 0:
            time.sleep(0.05)
        pause(True)
        reset()
        time.sleep(0.3)
        recording.set()
        pause(False)
        # Until SECONDS, or until time stops advancing: the node pauses itself when the state leaves its domain
        # (Atwood's mass reaching the pulley) or the integrator fails.
        stopped_at, last, last_change = None, -1.0, time.monotonic()
        while not done.wait(0.1):
            with lock:
                now = max(states) if states else -1.0
            if now != last:
                last, last_change = now, time.monotonic()
            elif time.monotonic() - last_change > 2.0:
                stopped_at = now
                break
        recording.clear()

        with lock:
            et = sorted(energy)
            st = sorted(states)
            e = [energy[t] for t in et]
            s = [states[t] for t in st]
            ft = sorted(forces)
            f = [forces[t] for t in ft]
        names = list(s[0].name)
        plotted = CONSTRAINTS[system] if not is_file else (list(f[0].names) if f else [])
        if plotted and not f:
            sys.exit("scripts/plot: no constraint_forces received")
        pushed = [t for t, m in zip(st, s) if any(abs(q) > 0.0 for q in m.effort)]
        span = (pushed[0], pushed[-1] + 0.01) if pushed else (1.0, 2.0)
        rows = 1 + len(names) + (1 if plotted else 0)
        fig, axes = plt.subplots(rows, 1, figsize=(11, 3.0 + 2.0 * (rows - 1)), sharex=True,
                                 gridspec_kw={"height_ratios": [2] + [2 if plotted and r == rows - 1 else 1
                                                                       for r in range(1, rows)]})
        ax = axes[0]
        # Changes since t = 0: U's zero is arbitrary (Atwood's is -30 J), and E - E(0) = W is the balance to see.
        u0, e0 = e[0].potential, e[0].total
        ax.plot(et, [m.kinetic for m in e], label="T (kinetic)")
        ax.plot(et, [m.potential - u0 for m in e], label="U - U(0)  (U(0) = %.4g J)" % u0)
        ax.plot(et, [m.total - e0 for m in e], label="E - E(0)  (E = T + U, E(0) = %.4g J)" % e0, linewidth=3)
        ax.plot(et, [m.input_work for m in e], label="W (work of the applied force)")
        ax.plot(et, [m.total - e0 - m.input_work for m in e], "k--", label="E - E(0) - W (stays 0)")
        ax.axvspan(*span, color="0.9", zorder=0, label="push: %s, t = %.2f to %.2f s" % ((push_text,) + span))
        ax.set_ylabel("energy (J)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
        title = "%s (%d samples, simulation time, %s formulation)" % (
            TITLES.get(system, equations.system), len(s), "the file's" if is_file else formulation)
        if stopped_at is not None:
            title += "\nthe node stopped at t = %.2f s (it left its domain or the integrator failed)" % stopped_at
        ax.set_title(title)
        ax.grid(alpha=0.3)
        for j, name in enumerate(names):
            axes[1 + j].plot(st, [m.position[j] for m in s], color="C%d" % (5 + j))
            axes[1 + j].set_ylabel("%s (%s)" % (name, UNITS.get(name, "")))
            axes[1 + j].axvspan(*span, color="0.9", zorder=0)
            axes[1 + j].grid(alpha=0.3)
        if plotted:
            ax = axes[-1]
            for k, name in enumerate(plotted):
                i = list(f[0].names).index(name)
                ax.plot(ft, [m.forces[i] for m in f], color="C%d" % (8 + k), label=FORCE_LABELS.get(name, name))
            ax.axvspan(*span, color="0.9", zorder=0)
            ax.set_ylabel("constraint force (N)")
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("t (s)")
        fig.tight_layout()
        fig.savefig(out, dpi=80)
        print("scripts/plot: wrote %s (%d energy and %d joint-state samples over %.1f s)" % (out, len(e), len(s), seconds))
    finally:
        rospy.signal_shutdown("done")
        for p in (node, core):
            if p is not None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()


if __name__ == "__main__":
    main()
