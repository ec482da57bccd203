# Atwood's machine (the built-in atwood_machine): masses m_1 and m_2 on a rope of length l over a pulley of radius R;
# z is the depth of mass 1 below the pulley.
name: atwood_machine_file
description: Atwood's machine
parameters:
  mass1: {value: 1.05, unit: kg, symbol: m_1, min: 0}
  mass2: {value: 1.0, unit: kg, symbol: m_2, min: 0}
  rope_length: {value: 3.0, unit: m, symbol: l, min: 0}
  gravity: {value: 9.81, unit: m/s^2, symbol: g, min: 0}
  pulley_radius: {value: 0.1, unit: m, symbol: R, min: 0}
coordinates:
  - {name: z, unit: m, domain: [0, 3.0]}
particles:
  - {name: mass1, mass: m_1, position: [-R, -z]}
  - {name: mass2, mass: m_2, position: [R, -(l - z)]}
potential: -m_1*g*z - m_2*g*(l - z)
inputs:
  - {name: F, particle: mass1, force: [0, -F], unit: N, description: downward force on mass 1}
initial_position: [1.5]
