# A physical pendulum: a uniform rod of length L on a pivot at its top end, its angle from the downward vertical.
# Its moment of inertia about the pivot is m L^2 / 3 (m L^2 / 12 about its centre, the shape's, plus m (L/2)^2), so
# small oscillations have the period 2 pi sqrt(2 L / (3 g)).
name: physical_pendulum
description: Physical pendulum (a uniform rod on a pivot)
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: the rod's mass}
  L: {value: 1.0, unit: m, min: 0, description: the rod's length}
  g: {value: 9.81, unit: m/s^2}
coordinates:
  - {name: theta, unit: rad, description: the rod's angle from the downward vertical}
bodies:                # the rod lies along its body's y axis: at angle 0 it hangs straight down
  - {name: rod, mass: m, position: [L/2*sin(theta), -L/2*cos(theta)], angle: theta, shape: {rod: L}}
potential: -m*g*L/2*cos(theta)
inputs:
  - {name: tau, body: rod, torque: tau, unit: N m, description: torque on the rod}
  - {name: push, body: rod, force: [push, 0], point: [0, -L/2], unit: N, description: horizontal push at the free end}
initial_position: [0.3]
initial_velocity: [0.0]
