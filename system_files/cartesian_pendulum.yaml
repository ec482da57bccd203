# A simple pendulum in its bob's Cartesian coordinates (x, y), the rod kept as a holonomic constraint with a
# Lagrange multiplier instead of being eliminated by an angle: f = (l^2 - x^2 - y^2) / (2 l) = 0. On the circle
# |grad f| = 1, so the constraint force lambda |grad f| that constraint_forces reports is the rod's tension in N
# (positive pulling the bob towards the pivot, where f > 0). Integrated with ida (the default for a file with
# constraints) or variational.
name: cartesian_pendulum
description: Pendulum in Cartesian coordinates
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: mass of the bob}
  l: {value: 1.0, unit: m, min: 0, description: length of the rod}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
coordinates:
  - {name: x, unit: m, description: the bob's horizontal position}
  - {name: y, unit: m, description: the bob's height above the pivot}
particles:
  - {name: bob, mass: m, position: [x, y]}
potential: m*g*y
constraints:           # f(q) = 0, each kept with its multiplier lambda_<name>
  - {name: rod, f: (l^2 - x^2 - y^2)/(2*l), description: the rod holds the bob at distance l from the pivot}
inputs:
  - {name: push, particle: bob, force: [push, 0], unit: N, description: horizontal push on the bob}
links:
  - [origin, bob]
initial_position: [0.479425538604203, -0.8775825618903728]  # l (sin 0.5, -cos 0.5): 0.5 rad from the vertical
initial_velocity: [0.0, 0.0]
