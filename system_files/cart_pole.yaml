# The cart-pole of Barto, Sutton and Anderson (1983) and Gym's CartPole: a cart on a frictionless track and a uniform
# pole of half-length l on a pivot on the cart, its angle from upright, positive towards +x. Gym's parameters: the
# pole's moment of inertia about its centre m_p (2 l)^2 / 12, the one its rod shape gives.
name: cart_pole
description: Cart-pole (Barto, Sutton and Anderson 1983)
parameters:
  m_c: {value: 1.0, unit: kg, min: 0, description: the cart's mass}
  m_p: {value: 0.1, unit: kg, min: 0, description: the pole's mass}
  l: {value: 0.5, unit: m, min: 0, description: half the pole's length}
  g: {value: 9.8, unit: m/s^2}
coordinates:
  - {name: x, unit: m, description: the cart's position along the track}
  - {name: theta, unit: rad, description: "the pole's angle from upright, positive towards +x"}
particles:
  - {name: cart, mass: m_c, position: [x, 0]}
bodies:                # the pole along its body's y axis: upright at angle 0, leaning to +x at angle -theta
  - {name: pole, mass: m_p, position: [x + l*sin(theta), l*cos(theta)], angle: -theta, shape: {rod: 2*l}}
potential: m_p*g*l*cos(theta)
inputs:
  - {name: F, particle: cart, force: [F, 0], unit: N, description: horizontal force on the cart}
initial_position: [0.0, 0.1]
initial_velocity: [0.0, 0.0]
