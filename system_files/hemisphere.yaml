# A particle sliding without friction on top of a smooth hemisphere of radius R: the surface a one-sided constraint
# (x^2 + y^2 - R^2) / (2 R) >= 0. Started at the top with speed v0, it presses on the surface until the surface's
# force reaches zero, at cos(theta) = (2 + v0^2 / (g R)) / 3 (0.6709 here, 47.9 degrees from the top), and flies
# off on a parabola.
name: hemisphere
description: Particle sliding off a hemisphere
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: mass of the particle}
  g: {value: 9.81, unit: m/s^2, description: gravitational acceleration}
  R: {value: 2.0, unit: m, min: 0, description: the hemisphere's radius}
coordinates:
  - {name: x, unit: m, description: the particle's horizontal position from the centre}
  - {name: y, unit: m, description: the particle's height above the centre}
particles:
  - {name: bead, mass: m, position: [x, y]}
potential: m*g*y
unilateral_constraints:
  - {name: surface, f: (x^2 + y^2 - R^2)/(2*R), description: the hemisphere's surface}
initial_position: [0.0, 2.0]
initial_velocity: [0.5, 0.0]
