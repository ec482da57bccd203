#!/usr/bin/env bash
# scripts/screenshot end to end: the PNG exists, has the asked size, is not one flat colour, shows the cart's blue box
# (so rviz drew the markers), and no Xvfb or rviz process is left behind. Then across a reset under /clock
# (--reset): rviz, on /use_sim_time, shows the cart after simulated time went back to 0 as it did before. Then
# mid-pull (--pull): the pull's orange arrow and the dragged marker are drawn. Exit 77 (CTest's skip code here) where
# Xvfb, rviz, ImageMagick or xdotool is missing (scripts/setup --screenshot installs them).
#   test/check_screenshot.sh DEVEL_SPACE
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for tool in Xvfb rviz import convert identify xdotool; do
  command -v "$tool" >/dev/null || { echo "$tool is not installed: skipped"; exit 77; }
done
/usr/bin/python3 -c "import visualization_msgs.msg" 2>/dev/null ||
  { echo "python3-visualization-msgs is not installed: skipped"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
before="$(pgrep -x 'Xvfb|rviz' | sort)"
# rviz on Mesa's software renderer has been seen to crash at start (SIGSEGV, once in about 20 runs, on a loaded
# 2-core machine): a second attempt is allowed, and reported.
shoot() {
  for attempt in 1 2; do
    LAGRANGIAN_SIM_DEVEL="$1" "$root/scripts/screenshot" cart_pendulum "$2" --no-build --seconds 2 --size 800x600 \
      "${@:3}" && return 0
    echo "scripts/screenshot failed (attempt $attempt)"
  done
  echo "FAIL: scripts/screenshot failed twice"
  exit 1
}
# The fraction of the 3-D view (the right part of the window; the Displays panel on the left has blue labels of its
# own) within a fuzz of a colour.
colourFraction() {
  convert "$1" -gravity east -crop 60%x100%+0+0 +repage -fuzz "$3" -fill black +opaque "$2" -fill white -opaque "$2" \
    -format '%[fx:mean]' info:
}
# The cart's colour: an RGB (0.2, 0.4, 0.9) box, lit, so within a fuzz.
cartFraction() {
  colourFraction "$1" 'rgb(51,102,230)' 12%
}
shoot "$1" "$work/shot.png"
status=0
size="$(identify -format '%wx%h' "$work/shot.png")"
[ "$size" = 800x600 ] && echo "ok: 800x600" || { echo "FAIL: the PNG is $size, expected 800x600"; status=1; }
colours="$(identify -format '%k' "$work/shot.png")"
((colours > 100)) && echo "ok: $colours colours" || { echo "FAIL: only $colours colours: a blank picture"; status=1; }
blue="$(cartFraction "$work/shot.png")"
if awk -v f="$blue" 'BEGIN { exit !(f > 0.002) }'; then
  echo "ok: the cart's blue covers a fraction $blue of the 3-D view"
else
  echo "FAIL: no cart in the 3-D view (blue fraction $blue)"
  status=1
fi
shoot "$1" "$work/after_reset.png" --reset "$work/before_reset.png"
before_blue="$(cartFraction "$work/before_reset.png")"
after_blue="$(cartFraction "$work/after_reset.png")"
# The cart is the same box at another place: the same area within a quarter (edges, the pole across it).
if awk -v a="$after_blue" -v b="$before_blue" 'BEGIN { exit !(b > 0.002 && a > 0.75 * b && a < 1.25 * b) }'; then
  echo "ok: across a reset under /clock the cart covers $before_blue of the 3-D view before and $after_blue after"
else
  echo "FAIL: the cart covers $before_blue of the 3-D view before the reset and $after_blue after"
  status=1
fi
shoot "$1" "$work/pull.png" --pull bob 0.4 0 -0.3
# The arrow's orange, rgb(1, 0.45, 0) lit, and the marker's amber, rgb(1, 0.75, 0.1) at alpha 0.6 over the dark
# background: each covers some of the 3-D view.
arrow="$(colourFraction "$work/pull.png" 'rgb(255,115,0)' 15%)"
marker="$(colourFraction "$work/pull.png" 'rgb(155,121,33)' 10%)"
if awk -v a="$arrow" -v m="$marker" 'BEGIN { exit !(a > 0.0002 && m > 0.0005) }'; then
  echo "ok: mid-pull the arrow covers $arrow and the dragged marker $marker of the 3-D view"
else
  echo "FAIL: mid-pull the arrow covers $arrow (> 0.0002) and the marker $marker (> 0.0005) of the 3-D view"
  status=1
fi
after="$(pgrep -x 'Xvfb|rviz' | sort)"
left="$(comm -13 <(echo "$before") <(echo "$after"))"
[ -z "$left" ] && echo "ok: no Xvfb or rviz left" || { echo "FAIL: left behind: $left"; status=1; }
exit $status
