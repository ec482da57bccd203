# A ladder (a uniform rod of length L) sliding down a frictionless wall (x = 0) on a frictionless floor (y = 0): its
# centre (x, y) and its angle theta from the vertical, the top end kept on the wall and the foot on the floor by two
# constraints with multipliers. Their forces are the wall's and the floor's normal forces: released from rest at
# theta0, the wall's falls to zero when the top has come down to 2/3 of its initial height, cos(theta) =
# 2/3 cos(theta0), where a real ladder leaves the wall. The constraints here are two-sided and hold it on (past that
# instant the wall force is negative, a pull no wall exerts): ladder_leaving_wall.yaml has the wall and the floor as
# one-sided constraints, and leaves the wall there.
name: ladder
description: Ladder sliding down a wall
parameters:
  m: {value: 10.0, unit: kg, min: 0}
  L: {value: 3.0, unit: m, min: 0}
  g: {value: 9.81, unit: m/s^2}
coordinates:
  - {name: x, unit: m, description: the centre's distance from the wall}
  - {name: y, unit: m, description: the centre's height}
  - {name: theta, unit: rad, description: "the ladder's angle from the vertical, its foot away from the wall"}
bodies:                # along its body's y axis, from the foot up to the top
  - {name: ladder, mass: m, position: [x, y], angle: theta, shape: {rod: L}}
potential: m*g*y
constraints:
  - name: wall
    f: x - L/2*sin(theta)
    force_direction: [1, 0, 0]
    description: the top end stays on the wall
    force: "the wall's normal force on the top, N (positive pushing away from the wall)"
  - name: floor
    f: y - L/2*cos(theta)
    force_direction: [0, 1, 0]
    description: the foot stays on the floor
    force: "the floor's normal force on the foot, N (positive pushing up)"
initial_position: [0.5130302149885031, 1.4095389311788626, 0.3490658503988659]
initial_velocity: [0.0, 0.0, 0.0]
