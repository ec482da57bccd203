# The pendulum on a cart (the built-in cart_pendulum) as a system file: a cart Q on a horizontal rail and a bob P on
# a massless rod of length l, theta from the upward vertical (the notes' plane, e_y up).
name: cart_pendulum_file
description: Pendulum on a cart
parameters:
  cart_mass: {value: 1.0, unit: kg, symbol: m_Q, min: 0, description: mass of the cart}
  bob_mass: {value: 0.1, unit: kg, symbol: m_p, min: 0, description: mass of the bob}
  length: {value: 0.5, unit: m, symbol: l, min: 0, description: rod length}
  gravity: {value: 9.81, unit: m/s^2, symbol: g, min: 0, description: gravitational acceleration}
coordinates:
  - {name: x, unit: m}
  - {name: theta, unit: rad}
particles:
  - {name: cart, mass: m_Q, position: [x, 0]}
  - {name: bob, mass: m_p, position: [x + l*sin(theta), l*cos(theta)]}
potential: m_p*g*l*cos(theta)
inputs:
  - {name: F, particle: cart, force: [F, 0], unit: N, description: force on the cart along +x}
initial_position: [0.0, 0.1]
initial_velocity: [0.0, 0.0]
