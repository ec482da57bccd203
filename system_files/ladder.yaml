# A ladder (a uniform rod of length L) sliding down a frictionless wall (x = 0) on a frictionless floor (y = 0): its
# centre (x, y) and its angle theta from the vertical, the foot kept on the floor by a constraint with a multiplier
# (integrated by IDA) and the top against the wall, a one-sided constraint that pushes and never pulls. Released from
# rest at theta0, the wall's force falls to zero when the top has come down to 2/3 of its initial height, cos(theta) =
# 2/3 cos(theta0), and the ladder leaves the wall there, sliding on along the floor. (ladder_leaving_wall.yaml has the
# floor one-sided too, integrated by CVODE.)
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
  - name: floor
    f: y - L/2*cos(theta)
    force_direction: [0, 1, 0]
    description: the foot stays on the floor
    force: "the floor's normal force on the foot, N (positive pushing up)"
unilateral_constraints:
  - name: wall
    f: x - L/2*sin(theta)
    force_direction: [1, 0, 0]
    description: the top end against the wall
    force: "the wall's normal force on the top, N (pushing away from the wall)"
initial_position: [0.5130302149885031, 1.4095389311788626, 0.3490658503988659]
initial_velocity: [0.0, 0.0, 0.0]
