# The Chaplygin sleigh: a rigid body on a plane, held by a knife edge at a point P a distance a behind its centre of
# mass along its heading theta, which cannot slide sideways: the velocity of P along the left normal
# (-sin(theta), cos(theta)) is zero, -sin(theta) x' + cos(theta) y' - a theta' = 0 (x, y the centre of mass). No
# forces act in the plane, so the energy is conserved; with u the forward speed and w = theta' the turning rate,
# u' = a w^2 and (I_c + m a^2) w' = -m a u w: the turning dies out and the sleigh ends on a straight line at the speed
# U = sqrt(2 E / m), u = U tanh(m a U t / (I_c + m a^2) + atanh(u0 / U)).
name: chaplygin_sleigh
description: Chaplygin sleigh
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: the sleigh's mass}
  I_c: {value: 0.05, unit: kg m^2, min: 0, description: its moment of inertia about its centre of mass}
  a: {value: 0.2, unit: m, description: the centre of mass's distance ahead of the blade}
coordinates:
  - {name: x, unit: m, description: the centre of mass along e_x}
  - {name: y, unit: m, description: the centre of mass along e_y}
  - {name: theta, unit: rad, description: the heading from e_x}
bodies:
  - {name: sleigh, mass: m, position: [x, y], angle: theta, inertia: I_c, shape: {box: [0.5, 0.25]}}
velocity_constraints:
  - name: blade
    coefficients: [-sin(theta), cos(theta), -a]
    force_direction: [-sin(theta), cos(theta), 0]
    description: the blade at P = (x - a cos(theta), y - a sin(theta)) does not slide sideways
    force: the plane's lateral force on the blade, N, along the sleigh's left normal (-sin(theta), cos(theta))
initial_position: [0.0, 0.0, 0.0]
initial_velocity: [0.5, 0.4, 2.0]   # u0 = 0.5 m/s forward, w0 = 2 rad/s: the centre moves sideways at a w0
