# A uniform rod of length L hanging from a ball joint at its top end, free to swing in any direction: a spherical
# pendulum with the rod's inertia, in space (world axes, z up). theta is the rod's angle from the downward vertical,
# phi its azimuth; the rod lies along its body's z axis. About the pivot its moment is I = m L^2 / 3, so that
# T = I (theta'^2 + sin^2(theta) phi'^2) / 2 and U = -m g (L / 2) cos(theta). It moves on a cone of half-angle theta_0
# at phi'^2 = 3 g / (2 L cos(theta_0)) (the default state); p_phi = I sin^2(theta) phi' and the energy are conserved.
name: rod_pendulum_3d
description: Rod pendulum in 3-D (a spherical pendulum with the rod's inertia)
dimension: 3
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: mass of the rod}
  L: {value: 1.0, unit: m, min: 0, description: length of the rod}
  g: {value: 9.81, unit: m/s^2, min: 0, description: gravitational acceleration}
coordinates:
  - {name: theta, unit: rad, domain: [0.0, 3.141592653589793], description: the rod's angle from the downward vertical}
  - {name: phi, unit: rad, description: its azimuth about the vertical}
bodies:
  - name: rod
    mass: m
    position: [L/2*sin(theta)*cos(phi), L/2*sin(theta)*sin(phi), -L/2*cos(theta)]   # R (0, 0, -L/2)
    orientation: [{z: phi}, {y: -theta}]       # the rod along its z axis, its free end at R (0, 0, -L)
    shape: {rod: L}
potential: -m*g*L/2*cos(theta)
inputs:
  - {name: F, body: rod, force: [F, 0, 0], point: [0, 0, -L/2], unit: N, description: "push along world x at the free end"}
initial_position: [0.6, 0.0]
initial_velocity: [0.0, 4.222453155222535]
