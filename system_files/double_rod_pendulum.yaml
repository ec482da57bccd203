# A double pendulum of two uniform rods (compound pendulum): rod 1 on a pivot at its top end, rod 2 on a pin at
# rod 1's lower end, both angles from the downward vertical.
name: double_rod_pendulum
description: Double pendulum of two uniform rods
parameters:
  m1: {value: 1.0, unit: kg, min: 0}
  m2: {value: 0.5, unit: kg, min: 0}
  L1: {value: 1.0, unit: m, min: 0}
  L2: {value: 0.8, unit: m, min: 0}
  g: {value: 9.81, unit: m/s^2}
coordinates:
  - {name: theta1, unit: rad, description: rod 1's angle from the downward vertical}
  - {name: theta2, unit: rad, description: rod 2's angle from the downward vertical}
bodies:
  - {name: rod1, mass: m1, position: [L1/2*sin(theta1), -L1/2*cos(theta1)], angle: theta1, shape: {rod: L1}}
  - name: rod2
    mass: m2
    position: [L1*sin(theta1) + L2/2*sin(theta2), -L1*cos(theta1) - L2/2*cos(theta2)]
    angle: theta2
    shape: {rod: L2}
potential: -m1*g*L1/2*cos(theta1) - m2*g*(L1*cos(theta1) + L2/2*cos(theta2))
inputs:
  - {name: tau1, body: rod1, torque: tau1, unit: N m, description: torque on rod 1}
initial_position: [1.5, 0.5]
initial_velocity: [0.0, 0.0]
