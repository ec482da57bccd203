# The ladder of ladder.yaml (a uniform rod of length L, its centre (x, y) and its angle theta from the vertical) with
# the floor one-sided too: both are one-sided constraints, pushing and never pulling, and CVODE integrates it (IDA
# ladder.yaml, whose floor is kept). Released from rest at theta0,
# both push at first; the wall's force reaches zero when the top has come down to 2/3 of its initial height,
# cos(theta) = 2/3 cos(theta0), and the ladder leaves the wall there and slides on, on the floor alone, until it lies
# flat.
name: ladder_leaving_wall
description: Ladder sliding down a wall it leaves
parameters:
  m: {value: 10.0, unit: kg, min: 0, description: the ladder's mass}
  L: {value: 3.0, unit: m, min: 0, description: the ladder's length}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
coordinates:
  - {name: x, unit: m, description: the centre's distance from the wall}
  - {name: y, unit: m, description: the centre's height}
  - {name: theta, unit: rad, description: "the ladder's angle from the vertical, its foot away from the wall"}
bodies:                # along its body's y axis, from the foot up to the top
  - {name: ladder, mass: m, position: [x, y], angle: theta, shape: {rod: L}}
potential: m*g*y
unilateral_constraints:
  - name: wall
    f: x - L/2*sin(theta)
    force_direction: [1, 0, 0]
    description: the top end against the wall
    force: "the wall's normal force on the top, N (pushing away from the wall)"
  - name: floor
    f: y - L/2*cos(theta)
    force_direction: [0, 1, 0]
    description: the foot on the floor
    force: "the floor's normal force on the foot, N (pushing up)"
initial_position: [0.5130302149885031, 1.4095389311788626, 0.3490658503988659]
initial_velocity: [0.0, 0.0, 0.0]
