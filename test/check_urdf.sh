#!/usr/bin/env bash
# The URDFs: what the robot_description tool writes for each system parses with check_urdf (Debian's
# liburdfdom-tools) and equals the committed urdf/<system>.urdf (so it cannot go stale); a bad parameter is refused
# by name; all_systems.launch's layout and the shipped robot (seven_joint_arm) parse.
#   test/check_urdf.sh ROBOT_DESCRIPTION_TOOL SOURCE_DIR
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
for system in atwood_machine cart_pendulum spring_pendulum; do
  out="$work/$system.urdf"
  "$tool" "$system" --config "$src/config/$system.yaml" >"$out" || fail "$system: the robot_description tool exited $?"
  if check_urdf "$out" >"$work/check.log" 2>&1 && grep -q "Successfully Parsed XML" "$work/check.log"; then
    echo "ok: $system: check_urdf parses it: $(grep -c '^ *child(' "$work/check.log") links below the root"
  else
    cat "$work/check.log"
    fail "$system: check_urdf rejects the generated URDF"
  fi
  if cmp -s "$out" "$src/urdf/$system.urdf"; then
    echo "ok: $system: urdf/$system.urdf is what the tool writes"
  else
    diff "$src/urdf/$system.urdf" "$out" | head -20
    fail "$system: urdf/$system.urdf is stale; regenerate it with scripts/update_urdf"
  fi
  # The prefixed variant (several instances) parses too.
  "$tool" "$system" --prefix second --root map >"$work/prefixed.urdf" && check_urdf "$work/prefixed.urdf" >/dev/null ||
    fail "$system: the URDF with --prefix second --root map does not parse"
done
# System files: a link per particle on a floating joint from the root (the node broadcasts those frames).
for file in double_pendulum rotating_hoop cart_pole knife_edge heavy_top tumbling_book_quaternion; do
  out="$work/$file.urdf"
  "$tool" "$src/system_files/$file.yaml" >"$out" || fail "$file.yaml: the robot_description tool exited $?"
  if check_urdf "$out" >"$work/check.log" 2>&1 && grep -q "Successfully Parsed XML" "$work/check.log"; then
    echo "ok: $file.yaml: check_urdf parses it: $(grep -c 'type="floating"' "$out") floating joints"
  else
    cat "$work/check.log"
    fail "$file.yaml: check_urdf rejects the generated URDF"
  fi
done
[ "$(grep -c 'type="floating"' "$work/double_pendulum.urdf")" = 2 ] || fail "double_pendulum.yaml: not 2 floating joints"
grep -q '<joint name="bob2_floating" type="floating">' "$work/double_pendulum.urdf" ||
  fail "double_pendulum.yaml: no floating joint named bob2_floating"
# bob2 starts at (l1 sin 1 + l2 sin 0.5, -l1 cos 1 - l2 cos 0.5) in the notes' plane: world (x, 0, y).
grep -q 'origin xyz="1.1770688[0-9]* 0 -1.1546100[0-9]*"' "$work/double_pendulum.urdf" ||
  fail "double_pendulum.yaml: bob2's joint is not at its initial position"
# The cart-pole's pole (a rigid body) starts at (l sin 0.1, l cos 0.1), turned by -0.1 about e_z (world -y): pitch 0.1.
grep -q 'origin xyz="0.04991670832[0-9]* 0 0.49750208[0-9]*" rpy="0 0.1 0"' "$work/cart_pole.urdf" ||
  fail "cart_pole.yaml: the pole's joint is not at its initial position and angle"
# The heavy top (a body in space) starts tilted by theta = 0.5 about x (psi = phi = 0): its centre at
# R (0, 0, l) = (0, -l sin 0.5, l cos 0.5) with l = 0.05, roll 0.5.
grep -q 'origin xyz="0 -0.0239712769[0-9]* 0.0438791280[0-9]*" rpy="0.5 0 0"' "$work/heavy_top.urdf" ||
  fail "heavy_top.yaml: the top's joint is not at its initial position and orientation"
for urdf in all_systems_layout seven_joint_arm; do
  if check_urdf "$src/urdf/$urdf.urdf" >/dev/null 2>&1; then
    echo "ok: urdf/$urdf.urdf parses"
  else
    fail "check_urdf rejects urdf/$urdf.urdf"
  fi
done
# Bad input: one message naming the parameter, exit status 1.
if "$tool" cart_pendulum --param length=-0.5 >/dev/null 2>"$work/err"; then
  fail "length = -0.5 was accepted"
elif grep -q "parameter 'length' (l, m) must be positive" "$work/err"; then
  echo "ok: a negative length is refused: $(head -n1 "$work/err")"
else
  cat "$work/err"
  fail "the message for length = -0.5 does not name the parameter"
fi
if "$tool" cart_pendulum --param lenght=1 >/dev/null 2>"$work/err" || ! grep -q "no parameter or option 'lenght'" "$work/err"; then
  cat "$work/err"
  fail "a misspelt parameter was not refused by name"
fi
# The system flags every tool shares: a parameter by its symbol, and the spring pendulum's option by its shorthand.
if ! "$tool" cart_pendulum --param l=2 | cmp -s - <("$tool" cart_pendulum --param length=2); then
  fail "--param l=2 (the symbol) and --param length=2 (the name) give different URDFs"
fi
if ! "$tool" spring_pendulum --spring-model applied_force >"$work/applied.urdf" ||
  ! grep -q "spring_model = applied_force" "$work/applied.urdf"; then
  fail "--spring-model applied_force is not taken"
fi
exit $status
