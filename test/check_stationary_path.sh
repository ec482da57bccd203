#!/usr/bin/env bash
# The stationary_path tool end to end: a path it finds and the velocity it reports (YAML), the two stationary paths
# of the hanging cart pendulum held for 1 s (at rest: a saddle past the conjugate point; a swing from a guess file: a
# minimum), the CSV it writes read back as a guess, and every bad input refused with a message and exit status 2.
#   test/check_stationary_path.sh STATIONARY_PATH_TOOL
set -uo pipefail
tool="$1"
# shellcheck source=test/tool_checks.sh
source "$(dirname "$0")/tool_checks.sh"
match=regex
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT

# Atwood's machine: the path of constant acceleration a = (m1 - m2) g / (m1 + m2) = 0.2393 m/s^2 from z = 1 to
# z = 1 in 2 s starts upward at v0 = -a T / 2 = -0.2393 m/s (the midpoint rule is exact for it).
expect "Atwood's machine up and back" 'atwood_machine --from 1 --to 1 --time 2 --steps 50' \
  "initial_velocity: \[-0\.23926829268[0-9]*\]" "final_velocity: \[0\.23926829268[0-9]*\]" \
  "negative_eigenvalues: 0" "steps: 50" "converged: true"
expect "the hanging cart pendulum at rest for 1 s" \
  'cart_pendulum --from 0,3.14159265358979 --to 0,3.14159265358979 --time 1 --steps 200' \
  "negative_eigenvalues: 1" "converged: true"
# A guess file: the header, then t and q at each of the N + 1 points, bent out to 2 rad.
/usr/bin/python3 -c '
import math
n = 200
print("t,x,theta")
for k in range(n + 1):
    print("%r,0,%r" % (k / n, math.pi + 2.0 * math.sin(math.pi * k / n)))' >"$dir/bent.csv"
expect "the swing from a guess file" \
  "cart_pendulum --from 0,3.14159265358979 --to 0,3.14159265358979 --time 1 --steps 200 --guess $dir/bent.csv --csv $dir/swing.csv" \
  "initial_velocity: \[[-0-9.e]+, [0-9.]+\]" "negative_eigenvalues: 0" "converged: true"
if [ "$(wc -l <"$dir/swing.csv")" -ne 202 ] || [ "$(head -n1 "$dir/swing.csv")" != "t,x,theta" ]; then
  fail "the CSV has $(wc -l <"$dir/swing.csv") lines and the header '$(head -n1 "$dir/swing.csv")'"
else
  echo "ok: the CSV has a header and N + 1 rows"
fi
expect "its own CSV as the guess converges at once" \
  "cart_pendulum --from 0,3.14159265358979 --to 0,3.14159265358979 --time 1 --steps 200 --guess $dir/swing.csv" \
  "negative_eigenvalues: 0" "converged: true"
out="$("$tool" spring_pendulum --from 1,0.5 --to 1.2,0.3 --time 0.5 2>&1)" &&
  grep -q "Stationary path of spring_pendulum (r,theta)" <<<"$out" && grep -q "action S = " <<<"$out" &&
  echo "ok: the text form" || fail "the text form: $out"

refuse "an unknown system" 'double_pendulum --from 0 --to 1 --time 1' "unknown system 'double_pendulum'"
refuse "the wrong number of coordinates" 'cart_pendulum --from 0 --to 1,2 --time 1' "--from has 1 coordinates"
refuse "q0 outside the domain" 'spring_pendulum --from -1,0 --to 1,0 --time 1' "q(0)"
refuse "q1 outside the domain" 'atwood_machine --from 1 --to 5 --time 1' "q(T)"
refuse "T = 0" 'cart_pendulum --from 0,3 --to 0,3 --time 0' "T must be positive"
refuse "N < 2" 'cart_pendulum --from 0,3 --to 0,3 --time 1 --steps 1' "--steps must be a whole number from 2"
refuse "a coordinate that is not a number" 'cart_pendulum --from 0,x --to 0,3 --time 1' "--from is 'x'"
refuse "an unknown parameter" 'cart_pendulum --from 0,3 --to 0,3 --time 1 --param mass=2' "no parameter or option 'mass'"
refuse "no convergence" 'cart_pendulum --from 0,3 --to 3,9 --time 0.5 --max-iterations 1' "the residual"
refuse "a missing --time" 'cart_pendulum --from 0,3 --to 0,3' "--time are required"
# The system flags every tool shares: the spring as an applied force is a force not in L, which the action leaves out.
refuse "a force of the system's own not in L" \
  'spring_pendulum --from 0.5,0.1 --to 0.5,0.2 --time 0.5 --spring-model applied_force' "forces of its own that are not in L"
expect "a parameter by its symbol" 'atwood_machine --from 1 --to 1 --time 2 --steps 50 --param m_1=1.1' \
  "negative_eigenvalues: 0"
refuse "an unknown option" 'cart_pendulum --from 0,3 --to 0,3 --time 1 --option colour=red' "no parameter or option 'colour'"
exit "$status"
