# The spring pendulum (the built-in spring_pendulum, spring in the potential): a bead of mass m on a spring of
# stiffness k and rest length r_0, r from the pivot and theta from the downward vertical.
name: spring_pendulum_file
description: Spring pendulum
parameters:
  mass: {value: 1.0, unit: kg, symbol: m, min: 0, description: mass of the bead}
  stiffness: {value: 20.0, unit: N/m, symbol: k, min: 0, description: spring stiffness}
  rest_length: {value: 0.0, unit: m, symbol: r_0, min: 0, description: spring rest length}
  gravity: {value: 9.81, unit: m/s^2, symbol: g, min: 0, description: gravitational acceleration}
coordinates:
  - {name: r, unit: m, domain: [0, 1.0e6]}
  - {name: theta, unit: rad}
particles:
  - {name: bead, mass: m, position: [r*sin(theta), -r*cos(theta)]}
potential: k*(r - r_0)^2/2 - m*g*r*cos(theta)
inputs:
  - {name: F_x, particle: bead, force: [F_x, 0], unit: N}
  - {name: F_y, particle: bead, force: [0, F_y], unit: N}
initial_position: [1.0, 0.5]
