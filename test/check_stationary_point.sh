#!/usr/bin/env bash
# The stationary_point tool end to end: the notes' worked example (x = -2/5, y = 1/5, lambda = -2/5, J = 1/5, a
# minimum, exact values included), two constraints in three variables, a minimum and a maximum of one problem from
# two guesses, and every bad input refused with a message naming it and exit status 2.
#   test/check_stationary_point.sh STATIONARY_POINT_TOOL
set -uo pipefail
tool="$1"
# shellcheck source=test/tool_checks.sh
source "$(dirname "$0")/tool_checks.sh"

expect "the notes' example" '--cost "x^2 + y^2" --constraint "y - 2*x - 1"' \
  "  x: -0.4" "  y: 0.2" "multipliers: [-0.4]" "cost: 0.2" "classification: minimum" \
  '    x: "-2/5"' '    y: "1/5"' '  multipliers: ["-2/5"]' '  cost: "1/5"'
expect "two constraints in three variables" \
  '--cost "x^2 + y^2 + z^2" --constraint "x + y + z - 1" --constraint "x - y"' \
  "  x: 0.333333333333" "  y: 0.333333333333" "  z: 0.333333333333" "classification: minimum" \
  '  multipliers: ["-2/3", "0"]'
expect "a minimum from one guess" '--cost "x + y" --constraint "x^2 + y^2 - 1" --guess x=-1,y=-0.5' \
  "  x: -0.707106781187" "classification: minimum" "exact: null"
expect "a maximum from another" '--cost "x + y" --constraint "x^2 + y^2 - 1" --guess x=1,y=0.5' \
  "  x: 0.707106781187" "cost: 1.41421356237" "classification: maximum"
expect "a line of minima" '--cost "(x - y)^2" --guess x=1,y=0' \
  "  x: 0.5" "  y: 0.5" "neutral_directions: 1" "classification: minimum" "exact: null"

refuse "a parse error" '--cost "x^2 +"' "cannot parse --cost 'x^2 +'"
refuse "an unknown variable in the guess" '--cost "x^2" --guess w=1' "--guess names 'w'"
refuse "more constraints than variables" '--cost "x^2" --constraint "x - 1" --constraint "x + 1"' \
  "2 constraints on 1 variables"
refuse "dependent constraints" '--cost "x^2 + y^2" --constraint "x + y - 1" --constraint "2*x + 2*y - 2"' \
  "dependent"
refuse "no stationary point" '--cost "x"' "no convergence"
refuse "no cost" '--constraint "x"' "--cost is required"
refuse "a bad format" '--cost "x^2" --format json' "--format must be"
# Hostile expressions: refused with the limit before GiNaC's parser sees them (which crashed on the first).
deep="$(printf 'sin(%.0s' {1..20000})x$(printf ')%.0s' {1..20000})"
refuse "a cost nested 20,000 deep" "--cost '$deep'" "longer than 20000 characters"
deep="$(printf 'sin(%.0s' {1..1000})x$(printf ')%.0s' {1..1000})"
refuse "a cost nested 1,000 deep" "--cost '$deep'" "nested more than 100 levels deep"
refuse "an exact power of 300 million digits" '--cost "x^2 + 2^1000000000"' "an integer power beyond 100"
refuse "a constraint with an expansion too large" '--cost "x^2" --constraint "(x + y + 1)^100000"' \
  "cannot parse --constraint"
exit $status
