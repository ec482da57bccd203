# A double pendulum: two point masses on massless rods, both angles from the downward vertical.
name: double_pendulum
description: Double pendulum
parameters:
  m1: {value: 1.0, unit: kg, min: 0}
  m2: {value: 1.0, unit: kg, min: 0}
  l1: {value: 1.0, unit: m, min: 0}
  l2: {value: 0.7, unit: m, min: 0}
  g: 9.81
coordinates:
  - {name: theta1, unit: rad}
  - {name: theta2, unit: rad}
particles:
  - {name: bob1, mass: m1, position: [l1*sin(theta1), -l1*cos(theta1)]}
  - {name: bob2, mass: m2, position: [l1*sin(theta1) + l2*sin(theta2), -l1*cos(theta1) - l2*cos(theta2)]}
potential: m1*g*(-l1*cos(theta1)) + m2*g*(-l1*cos(theta1) - l2*cos(theta2))
inputs:
  - {name: tau1, generalized_force: [tau1, 0], unit: N m, description: torque at the pivot}
  - {name: push, particle: bob2, force: [push, 0], unit: N, description: horizontal push on bob 2}
links:                 # rods drawn in rviz: particle to particle, or from the pivot (origin)
  - [origin, bob1]
  - [bob1, bob2]
initial_position: [1.0, 0.5]
initial_velocity: [0.0, 0.0]
