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
    for system in ("cart_pendulum", "spring_pendulum", "atwood_machine"):
        out = os.path.join(d, system + ".png")
        command = 'source "%s" && exec /usr/bin/python3 "%s" %s 3 "%s"' % (
            sys.argv[1], os.path.join(root, "scripts", "plot.py"), system, out)
        subprocess.run(["bash", "-c", command], check=True, timeout=120,
                       env=dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", "")))
        image = matplotlib.image.imread(out)
        height, width = image.shape[:2]
        assert (width, height) == (880, 80 * (3 + 2 * (2 if system != "atwood_machine" else 1))), (system, width, height)
        assert image.std() > 0.05, "%s: the plot is nearly one flat colour (std %.3f)" % (system, image.std())
        print("%s: %dx%d, pixel std %.3f" % (system, width, height, image.std()))
print("3 passed, 0 failed")
