# A knife edge (a skate) on an inclined plane: a blade that slides along its heading theta but not sideways, the
# velocity constraint -sin(theta) x' + cos(theta) y' = 0. No f(x, y, theta) = 0 integrates it (every configuration
# is reachable: slide, turn, slide), so it stays a constraint on the velocities, K_S = 1. The plane drawn is the
# incline's own: x down the slope, y across it, gravity's component along the plane g sin(alpha) along +x. Released
# moving downhill and turning at a constant rate omega, the skate does not run down the hill: it drifts across it at
# the mean speed g sin(alpha) / (2 omega), on the cycloid-like path
#   x = v0 sin(w t) / w + g sin(alpha) sin^2(w t) / (2 w^2),  y = v0 (1 - cos(w t)) / w + g sin(alpha) (t / 2 -
#   sin(2 w t) / (4 w)) / w.
name: knife_edge
description: Knife edge on an inclined plane
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: the skate's mass}
  I_c: {value: 0.01, unit: kg m^2, min: 0, description: its moment of inertia about the normal at its contact point}
  alpha: {value: 0.3, unit: rad, description: the incline's angle}
  g: {value: 9.81, unit: m/s^2}
coordinates:
  - {name: x, unit: m, description: the contact point down the slope}
  - {name: y, unit: m, description: the contact point across the slope}
  - {name: theta, unit: rad, description: the blade's heading from the downhill direction}
bodies:                # the blade along the body's x axis, its heading
  - {name: skate, mass: m, position: [x, y], angle: theta, inertia: I_c, shape: {box: [0.3, 0.04]}}
potential: -m*g*sin(alpha)*x
velocity_constraints:
  - name: blade
    coefficients: [-sin(theta), cos(theta), 0]
    force_direction: [-sin(theta), cos(theta), 0]
    description: the blade does not slide sideways
    force: the plane's lateral force on the blade, N, along its left normal (-sin(theta), cos(theta))
inputs:
  - {name: tau, body: skate, torque: tau, unit: N m, description: steering torque about the plane's normal}
  - {name: push, body: skate, force: [push*cos(theta), push*sin(theta)], point: [0, 0], unit: N,
     description: push along the blade}
initial_position: [0.0, 0.0, 0.0]
initial_velocity: [1.0, 0.0, 2.0]
