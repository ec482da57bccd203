# A pendulum hanging from a cart that a spring holds to its rest point: the cart (mass M) slides along the rail at x
# from the spring's rest point, the bob (mass m, massless rod of length l) hangs from it at theta from the downward
# vertical. Two coupled oscillators: the spring's and the pendulum's.
name: spring_cart_pendulum
description: Pendulum on a spring-mounted cart
parameters:
  cart_mass: {value: 1.0, unit: kg, symbol: M, min: 0, description: mass of the cart}
  bob_mass: {value: 0.5, unit: kg, symbol: m, min: 0, description: mass of the bob}
  length: {value: 0.8, unit: m, symbol: l, min: 0, description: rod length}
  stiffness: {value: 10.0, unit: N/m, symbol: k, min: 0, description: spring stiffness}
  gravity: {value: 9.81, unit: m/s^2, symbol: g, min: 0, description: gravitational acceleration}
coordinates:
  - {name: x, unit: m, description: the cart's position from the spring's rest point}
  - {name: theta, unit: rad, description: the pendulum's angle from the downward vertical}
particles:
  - {name: cart, mass: M, position: [x, 0]}
  - {name: bob, mass: m, position: [x + l*sin(theta), -l*cos(theta)]}
potential: k*x^2/2 - m*g*l*cos(theta)
inputs:
  - {name: F, particle: cart, force: [F, 0], unit: N, description: horizontal force on the cart}
links:
  - [origin, cart]
  - [cart, bob]
initial_position: [0.1, 0.6]
initial_velocity: [0.0, 0.0]
