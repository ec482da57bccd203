#!/usr/bin/env bash
# The files that repeat the systems' parameter tables are what the tables give: config/<system>.yaml and the
# parameter table of docs/ros_interface.md equal what the system_info tool writes (so no default is written a second
# time by hand), and each config holds exactly the defaults of the system's description.
#   test/check_generated.sh SYSTEM_INFO_TOOL SOURCE_DIR
set -uo pipefail
tool="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
fail() {
  echo "FAIL: $*"
  status=1
}
systems="$("$tool" --list)" || { echo "FAIL: system_info --list exited $?"; exit 1; }
[ -n "$systems" ] || fail "system_info --list printed no system"
for system in $systems; do
  "$tool" "$system" --config >"$work/$system.yaml" || fail "$system: system_info --config exited $?"
  if cmp -s "$work/$system.yaml" "$src/config/$system.yaml"; then
    echo "ok: config/$system.yaml is what the parameter table gives"
  else
    diff "$src/config/$system.yaml" "$work/$system.yaml" | head -20
    fail "config/$system.yaml differs from the parameter table; regenerate it with scripts/update_config"
  fi
done
"$tool" --parameter-table >"$work/table.md" || fail "system_info --parameter-table exited $?"
/usr/bin/python3 - "$src/docs/ros_interface.md" "$work/table.md" <<'PY' || status=1
import sys
readme = open(sys.argv[1], encoding="utf-8").read()
table = open(sys.argv[2], encoding="utf-8").read()
start = "<!-- The table below is written by scripts/update_config from the systems' parameter tables. -->\n"
end = "<!-- end of the written table -->\n"
if start not in readme or end not in readme:
    sys.exit("FAIL: docs/ros_interface.md has lost the markers around its parameter table")
body = readme[readme.index(start) + len(start):readme.index(end)]
if body != table:
    sys.exit("FAIL: docs/ros_interface.md's parameter table differs from the parameter tables; run scripts/update_config")
print("ok: docs/ros_interface.md's parameter table is what the parameter tables give (%d rows)" % (table.count("\n") - 2))
PY
# A bad call is refused with the usage and a non-zero status.
if "$tool" no_such_system --config >/dev/null 2>"$work/err"; then
  fail "an unknown system was accepted"
elif grep -q "unknown system 'no_such_system'" "$work/err"; then
  echo "ok: an unknown system is refused by name"
else
  cat "$work/err"
  fail "the refusal of an unknown system does not name it"
fi
exit $status
