# A three-link arm in space, written as a kinematic tree: a base turning about the vertical, then a shoulder and an
# elbow, each a solid cylinder of mass m, length L and radius r. Each tree entry is a joint (the coordinate), the link it moves and that
# link's inertial data, as URDF has them: the joint's origin in its parent link's frame (xyz, and rpy turns about
# the fixed x, y, z), its axis in the joint frame, the link's centre of mass in its own frame. The elbow's frame is
# turned by 0.3 rad about x, so the forearm swings out of the upper arm's plane. Its equations come from the tree's
# recursions; at three joints they are derived from L as well (`equations` prints them).
name: three_link_arm
description: A three-link arm in space (a turn about the vertical, then two pitch joints)
parameters:
  m: {value: 1.0, unit: kg, min: 0, description: mass of each link}
  L: {value: 0.4, unit: m, min: 0, description: length of each link}
  r: {value: 0.03, unit: m, min: 0, description: radius of each link}
  g: {value: 9.81, unit: m/s^2, min: 0, description: gravitational acceleration}
gravity: [0, 0, -g]
tree:   # the cylinders along their links' z axes
  - {joint: yaw, link: base, axis: [0, 0, 1], mass: m, center: [0, 0, L/2], shape: {cylinder: {radius: r, length: L}}}
  - {joint: shoulder, parent: base, link: upper_arm, origin: {xyz: [0, 0, L]}, axis: [0, 1, 0], mass: m, center: [0, 0, L/2], shape: {cylinder: {radius: r, length: L}}}
  - {joint: elbow, parent: upper_arm, link: forearm, origin: {xyz: [0, 0, L], rpy: [0.3, 0, 0]}, axis: [0, 1, 0], mass: m, center: [0, 0, L/2], shape: {cylinder: {radius: r, length: L}}}
initial_position: [0.0, 0.8, 0.5]
initial_velocity: [1.0, 0.0, 0.0]
