# A bead on a hoop of radius R that a motor turns about its vertical diameter at the fixed rate omega: a rheonomic
# system (the bead's position depends on t) in space (world axes, z up). theta is the bead's angle from the bottom of
# the hoop; the hoop starts in the x-z plane and turns about z. Above omega^2 = g / R the bottom is unstable and
# the bead settles about cos(theta) = g / (R omega^2). The motor does work, so T + U is not conserved; the Jacobi
# integral h = p theta' - L (the Energy message's jacobi_integral) is.
name: rotating_hoop
description: Bead on a rotating hoop
dimension: 3
parameters:
  m: {value: 0.1, unit: kg, min: 0, description: mass of the bead}
  R: {value: 0.5, unit: m, min: 0, description: radius of the hoop}
  omega: {value: 6.0, unit: rad/s, symbol: omega, description: the hoop's fixed rate about the vertical}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
coordinates:
  - {name: theta, unit: rad, description: the bead's angle from the bottom of the hoop}
particles:
  - {name: bead, mass: m, position: [R*sin(theta)*cos(omega*t), R*sin(theta)*sin(omega*t), -R*cos(theta)]}
potential: m*g*(-R*cos(theta))
inputs:
  - {name: tau, generalized_force: [tau], unit: N m, description: "torque along the hoop: friction, a push"}
links:                 # the hoop's radius to the bead, drawn in rviz
  - [origin, bead]
initial_position: [0.3]
initial_velocity: [0.0]
