#!/usr/bin/python3
"""scripts/plot end to end: a short run of each system writes a PNG of the expected size that is not one flat colour.
Exit 77 (CTest's skip code here) where matplotlib is not installed (scripts/setup --plot installs it).

    check_plot.py DEVEL/setup.bash     (sourced before each run, as a user would: the package's Python messages)
"""
import os
import subprocess
import sys
import tempfile

try:
    import matplotlib.image
except ImportError:
    print("python3-matplotlib is not installed: skipped")
    sys.exit(77)

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
with tempfile.TemporaryDirectory() as d:
    # Each system in its default formulation, and the cart pendulum in the constrained one (IDA, the same panels).
    for system, formulation in (("cart_pendulum", "minimal"), ("spring_pendulum", "minimal"),
                                ("atwood_machine", "minimal"), ("cart_pendulum", "constrained")):
        out = os.path.join(d, system + "_" + formulation + ".png")
        command = 'source "%s" && exec /usr/bin/python3 "%s" %s 3 "%s" --formulation %s' % (
            sys.argv[1], os.path.join(root, "scripts", "plot.py"), system, out, formulation)
        subprocess.run(["bash", "-c", command], check=True, timeout=120,
                       env=dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", "")))
        image = matplotlib.image.imread(out)
        height, width = image.shape[:2]
        # Energies, one panel per coordinate, and the constraint forces of the systems that have constraints.
        panels = {"cart_pendulum": 2 + 1, "spring_pendulum": 2, "atwood_machine": 1 + 1}[system]
        assert (width, height) == (880, 80 * (3 + 2 * panels)), (system, width, height)
        assert image.std() > 0.05, "%s: the plot is nearly one flat colour (std %.3f)" % (system, image.std())
        print("%s: %dx%d, pixel std %.3f" % (system, width, height, image.std()))
print("4 passed, 0 failed")
