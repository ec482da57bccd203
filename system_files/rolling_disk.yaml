# A vertical disk rolling without slipping on a horizontal plane: its contact point (x, y), heading theta and
# rolling angle phi, with the contact point's velocity that of rolling, x' = R cos(theta) phi',
# y' = R sin(theta) phi' (two velocity constraints, K_S = 2: every (x, y, theta, phi) is reachable). The plane drawn
# is the ground, seen from above; the disk, upright, shows as its diameter along its heading. T = m |r'|^2 / 2 +
# (m R^2 / 4) theta'^2 / 2 (about a diameter, the body's inertia) + (m R^2 / 2) phi'^2 / 2 (about the axle, the
# `lagrangian` term). Nothing drives it: theta' and phi' stay constant, and the disk runs round a circle of radius
# R phi' / theta', held on it by the ground's friction m R phi' theta' towards the centre.
name: rolling_disk
description: Vertical disk rolling on a plane
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: the disk's mass}
  R: {value: 0.3, unit: m, min: 0, description: its radius}
coordinates:
  - {name: x, unit: m, description: the contact point along e_x}
  - {name: y, unit: m, description: the contact point along e_y}
  - {name: theta, unit: rad, description: the heading from e_x}
  - {name: phi, unit: rad, description: the rolling angle}
bodies:
  - {name: disk, mass: m, position: [x, y], angle: theta, inertia: m*R^2/4, shape: {box: [2*R, 0.02]}}
lagrangian: m*R^2/4*phi_dot^2
velocity_constraints:
  - name: roll_x
    coefficients: [1, 0, 0, -R*cos(theta)]
    force_direction: [1, 0, 0, 0]
    description: rolling without slipping, along e_x
    force: the ground's friction force on the disk along e_x, N
  - name: roll_y
    coefficients: [0, 1, 0, -R*sin(theta)]
    force_direction: [0, 1, 0, 0]
    description: rolling without slipping, along e_y
    force: the ground's friction force on the disk along e_y, N
inputs:
  - {name: tau_roll, generalized_force: [0, 0, 0, tau_roll], unit: N m, description: torque about the axle}
  - {name: tau_steer, generalized_force: [0, 0, tau_steer, 0], unit: N m, description: torque about the vertical}
initial_position: [0.0, 0.0, 0.0, 0.0]
initial_velocity: [1.5, 0.0, 1.0, 5.0]   # phi' = 5 rad/s, theta' = 1 rad/s: a circle of radius 1.5 m
