# Lagrange's heavy symmetric top: a body symmetric about its own z axis, its tip on a fixed frictionless pivot at the
# origin, its centre of mass at distance l up that axis, in space (world axes, z up). Z-X-Z Euler angles about the
# body's own axes: psi the precession about the vertical, theta the tilt of the symmetry axis from it (the nutation),
# phi the spin about the symmetry axis. I_1 is the moment about a transverse axis through the centre of mass, I_3 the
# moment about the symmetry axis (those of a disk of radius 0.05 m here). psi and phi are cyclic: p_psi, p_phi and the
# energy are conserved. Released tilted and spinning without precession, it nutates between theta_0 and a lower
# turning point while it precesses in cusps; started at the rate of steady precession, theta stays constant.
name: heavy_top
description: Lagrange's heavy symmetric top
dimension: 3
parameters:
  m: {value: 0.5, unit: kg, min: 0, description: mass of the top}
  l: {value: 0.05, unit: m, min: 0, description: distance from the pivot to the centre of mass}
  I_1: {value: 3.125e-4, unit: kg m^2, min: 0, description: moment about a transverse axis through the centre of mass}
  I_3: {value: 6.25e-4, unit: kg m^2, min: 0, description: moment about the symmetry axis}
  r: {value: 0.05, unit: m, min: 0, description: radius of the drawn disk}
  g: {value: 9.81, unit: m/s^2, min: 0, description: gravitational acceleration}
coordinates:
  - {name: psi, unit: rad, description: precession about the vertical}
  - {name: theta, unit: rad, domain: [0.0, 3.141592653589793], description: tilt of the symmetry axis from the vertical}
  - {name: phi, unit: rad, description: spin about the symmetry axis}
bodies:
  - name: top
    mass: m
    position: [l*sin(psi)*sin(theta), -l*cos(psi)*sin(theta), l*cos(theta)]   # R (0, 0, l)
    orientation: [{z: psi}, {x: theta}, {z: phi}]
    inertia: {ixx: I_1, iyy: I_1, izz: I_3}
    shape: {cylinder: {radius: r, length: 0.2*r}}    # drawn; the inertia above is the physics
    description: the top, drawn as its disk
potential: m*g*l*cos(theta)
inputs:
  - {name: tau_z, body: top, torque: [0, 0, tau_z], unit: N m, description: "torque about the vertical (world z)"}
  - {name: tau_spin, body: top, body_torque: [0, 0, tau_spin], unit: N m, description: "torque about the symmetry axis"}
links:
  - [origin, top]      # the axle from the pivot to the centre of mass
initial_position: [0.0, 0.5, 0.0]
initial_velocity: [0.0, 0.0, 150.0]
