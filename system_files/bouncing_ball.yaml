# A ball dropped onto a floor it bounces on: the floor a one-sided constraint y >= 0 with restitution e. Each impact
# takes (1 - e^2) of the kinetic energy of the ball's vertical motion, the bounces reach e^(2k) h0, and the ball comes
# to rest at t = sqrt(2 h0 / g) (1 + e) / (1 - e) (1.35 s here), after which it slides on the frictionless floor.
name: bouncing_ball
description: Ball bouncing on a floor
parameters:
  m: {value: 0.5, unit: kg, min: 0, description: mass of the ball}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
  e: {value: 0.5, min: 0, description: the coefficient of restitution (0 to 1)}
coordinates:
  - {name: x, unit: m, description: the ball's horizontal position}
  - {name: y, unit: m, description: the ball's height above the floor}
particles:
  - {name: ball, mass: m, position: [x, y]}
potential: m*g*y
unilateral_constraints:
  - {name: floor, f: y, restitution: e, description: the floor y = 0}
inputs:
  - {name: push, particle: ball, force: [push, 0], unit: N, description: horizontal push on the ball}
initial_position: [0.0, 1.0]
initial_velocity: [0.2, 0.0]
