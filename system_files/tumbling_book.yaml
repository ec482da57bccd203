# A book tossed in the air, spinning about its intermediate axis: a free rigid box (edges a > b > c along its x, y
# and z axes, so that I_x < I_y < I_z) whose centre of mass flies a parabola while it turns by Euler's torque-free
# equations. Spin about the smallest or the largest axis is stable; about the intermediate one it is not, and the book
# flips over and back with the period 4 K(k) / omega_p of Jacobi's elliptic functions (the tennis-racket or
# Dzhanibekov effect). Z-X-Z Euler angles psi, theta, phi about the book's own axes; the initial state has its angular
# momentum along world z, which keeps theta away from the angles' singularity at 0 (theta = acos(I_z Omega_z / |L|)).
name: tumbling_book
description: A book tossed in the air (the intermediate-axis flip)
dimension: 3
parameters:
  m: {value: 0.5, unit: kg, min: 0, description: mass of the book}
  a: {value: 0.2, unit: m, min: 0, description: edge along the book's x axis}
  b: {value: 0.15, unit: m, min: 0, description: edge along the book's y axis (the intermediate axis)}
  c: {value: 0.03, unit: m, min: 0, description: edge along the book's z axis (its thickness)}
  g: {value: 9.81, unit: m/s^2, min: 0, description: gravitational acceleration}
coordinates:
  - {name: x, unit: m}
  - {name: y, unit: m}
  - {name: z, unit: m, description: height of the centre of mass}
  - {name: psi, unit: rad}
  - {name: theta, unit: rad, domain: [0.0, 3.141592653589793]}
  - {name: phi, unit: rad}
bodies:
  - name: book
    mass: m
    position: [x, y, z]
    orientation: [{z: psi}, {x: theta}, {z: phi}]
    shape: {box: [a, b, c]}
potential: m*g*z
inputs:
  - {name: F_z, body: book, force: [0, 0, F_z], unit: N, description: "upward force at the centre of mass"}
# Thrown up at 5 m/s, turning at 6 rad/s about its y axis with 0.05 rad/s about x and z: Omega = (0.05, 6, 0.05).
initial_position: [0.0, 0.0, 1.0, 0.0, 1.5580628484500958, 0.004767690036462654]
initial_velocity: [0.0, 0.0, 5.0, 6.000656662198243, 0.021393399884204495, -0.026407166828559092]
