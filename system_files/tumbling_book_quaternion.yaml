# The book of tumbling_book.yaml with its orientation as a unit quaternion (w, x, y, z) instead of Euler angles: four
# coordinates for three, with their norm kept as a holonomic constraint (integrated as a DAE, IDA by default), and
# no singular orientation anywhere. The rotation matrix is the quaternion's, written homogeneous (each entry
# quadratic), so that T = tr(R' J R'^T) / 2 (J = tr(I) / 2 - I, the form a `rotation` matrix gets) gives a
# nonsingular mass matrix also across the unit sphere; on the sphere it is Omega^T I Omega / 2.
name: tumbling_book_quaternion
description: A book tossed in the air, its orientation a unit quaternion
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
  - {name: q_w}
  - {name: q_x}
  - {name: q_y}
  - {name: q_z}
bodies:
  - name: book
    mass: m
    position: [x, y, z]
    rotation:
      - [q_w^2 + q_x^2 - q_y^2 - q_z^2, 2*(q_x*q_y - q_w*q_z), 2*(q_x*q_z + q_w*q_y)]
      - [2*(q_x*q_y + q_w*q_z), q_w^2 - q_x^2 + q_y^2 - q_z^2, 2*(q_y*q_z - q_w*q_x)]
      - [2*(q_x*q_z - q_w*q_y), 2*(q_y*q_z + q_w*q_x), q_w^2 - q_x^2 - q_y^2 + q_z^2]
    shape: {box: [a, b, c]}
potential: m*g*z
constraints:
  - {name: unit, f: q_w^2 + q_x^2 + q_y^2 + q_z^2 - 1, description: the quaternion has unit norm}
inputs:
  - {name: F_z, body: book, force: [0, 0, F_z], unit: N, description: "upward force at the centre of mass"}
# Thrown up at 5 m/s, turning at Omega = (0.05, 6, 0.05) rad/s about its own axes, from the identity orientation:
# q' = q (0, Omega) / 2.
initial_position: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]
initial_velocity: [0.0, 0.0, 5.0, 0.0, 0.025, 3.0, 0.025]
