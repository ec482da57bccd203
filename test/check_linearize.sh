#!/usr/bin/env bash
# The linearize tool end to end: the cart pendulum's A, B and poles upright and hanging (YAML), the spring
# pendulum's frequencies at rest, the symbolic A and B upright in the notes' symbols, and every bad input refused with
# a message and exit status 2.
#   test/check_linearize.sh LINEARIZE_TOOL
set -uo pipefail
tool="$1"
# shellcheck source=test/tool_checks.sh
source "$(dirname "$0")/tool_checks.sh"
match=regex

# Upright: dx''/dtheta = -m_p g / m_Q = -0.981, dtheta''/dtheta = (m_Q + m_p) g / (m_Q l) = 21.582, one pole at
# +sqrt(21.582) = 4.6456 and its mirror.
expect "the cart pendulum upright" 'cart_pendulum --position 0,0' \
  "state_names: \[x, theta, x_dot, theta_dot\]" "input_names: \[F, Q_x, Q_theta\]" \
  "  - \[0, -0\.981, 0, 0\]" "  - \[0, 21\.582, 0, 0\]" "  - \[1, 1, -2\]" "  - \[-2, -2, 44\]" \
  "eigenvalues_real: \[4\.6456431201[0-9]*, 0, 0, -4\.6456431201[0-9]*\]"
expect "the cart pendulum hanging" 'cart_pendulum --position 0,3.14159265358979' \
  "  - \[0, -21\.582, 0, 0\]" "eigenvalues_imag: \[4\.6456431201[0-9]*, 0, 0, -4\.6456431201[0-9]*\]"
# At rest r = r0 + m g / k = 0.4905 m: sqrt(k / m) = 4.4721 rad/s radially, sqrt(g / r) = 4.4721 rad/s in angle.
expect "the spring pendulum at rest" 'spring_pendulum --position 0.4905,0' \
  "  - \[-20, 0, 0, 0\]" "  - \[0, -20(\.0*[0-9]*)?, 0, 0\]"
expect "Atwood's machine" 'atwood_machine' "  - \[0\.487804878049, 0\.487804878049\]"
# The system flags every tool shares: the spring as an applied force gives the same A and B (the same motion), and a
# parameter by its symbol or its name the same B (1/m = 0.5 for m = 2 kg).
for spring in "--spring-model applied_force" "--option spring_model=applied_force"; do
  expect "the spring pendulum at rest, $spring" "spring_pendulum --position 0.4905,0 $spring" \
    "  - \[-20, 0, 0, 0\]" "  - \[0, -20(\.0*[0-9]*)?, 0, 0\]" "  - \[0, -1, 1, 0\]"
done
for mass in m=2 mass=2; do
  expect "a parameter given as $mass" "spring_pendulum --position 0.4905,0 --param $mass" "  - \[0, -0\.5, 0\.5, 0\]"
done
refuse "a parameter by name and symbol" 'spring_pendulum --param m=2 --param mass=3' "'mass' is given twice"
refuse "a bad option" 'spring_pendulum --spring-model spring' "'spring_model' must be 'potential' or 'applied_force'"
refuse "a file given an option" '"$(dirname "$0")/../system_files/double_pendulum.yaml" --spring-model potential' \
  "a system file has no options"
refuse "a non-finite linearisation" "spring_pendulum --input ' -1.04,839316.3,1e308,-1e308'" "is not finite"
# In symbols, at rest upright: -m_p g / m_Q and (m_Q + m_p) g / (m_Q l), in whatever order GiNaC prints the factors.
expect "the symbolic upright A and B" 'cart_pendulum --position 0,0 --symbolic' \
  '  - \["0", "0", "1", "0"\]' '  - \["0", "-[a-zA-Z0-9_^()*-]*", "0", "0"\]' \
  '  - \["0", "[a-zA-Z0-9_^()*-]*\((m_Q\+m_p|m_p\+m_Q)\)[a-zA-Z0-9_^()*-]*", "0", "0"\]' \
  '  - \["m_Q\^\(-1\)", "m_Q\^\(-1\)", "-[a-zA-Z0-9_^()*-]*"\]'
expect "the symbolic A in general" 'cart_pendulum --symbolic' '  - \["0", "0", "1", "0"\]'
refuse "an unknown system" 'double_pendulum' "unknown system 'double_pendulum'"
refuse "a short position" 'cart_pendulum --position 1' "--position has 1 entries; cart_pendulum needs 2 (x, theta)"
refuse "a short input" 'cart_pendulum --input 1,2' "--input has 2 entries; cart_pendulum needs 3 (F, Q_x, Q_theta)"
refuse "a position that is not a number" 'cart_pendulum --position 0,a' "--position is 'a', expected a number"
refuse "an unknown parameter" 'cart_pendulum --param mass=3' "cart_pendulum has no parameter or option 'mass'"
refuse "a position outside the domain" 'spring_pendulum --position -1,0' "r = -1 m"
refuse "an unknown format" 'cart_pendulum --format json' "--format must be 'text' or 'yaml'"
exit "$status"
