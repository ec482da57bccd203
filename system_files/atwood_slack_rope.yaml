# Atwood's machine whose rope can go slack: masses m_1 and m_2 hang at depths z_1 and z_2 below a pulley of radius R,
# and the rope of length l only pulls, a one-sided constraint l - z_1 - z_2 >= 0 (its tension >= 0). Thrown up at v
# from rest on the taut rope, mass 1 leaves it slack; both fall freely until the rope snaps taut at t = v / g, an
# impact of restitution e (0: an inextensible rope, which takes m_1 m_2 / (m_1 + m_2) v^2 / 2 of the energy), and the
# machine then runs as Atwood's on its taut rope.
name: atwood_slack_rope
description: Atwood's machine with a rope that can go slack
parameters:
  mass1: {value: 1.05, unit: kg, symbol: m_1, min: 0, description: mass 1}
  mass2: {value: 1.0, unit: kg, symbol: m_2, min: 0, description: mass 2}
  rope_length: {value: 3.0, unit: m, symbol: l, min: 0, description: the rope's length below the pulley}
  gravity: {value: 9.81, unit: m/s^2, symbol: g, min: 0, description: gravitational acceleration}
  pulley_radius: {value: 0.1, unit: m, symbol: R, min: 0, description: the pulley's radius}
  restitution: {value: 0.0, symbol: e, min: 0, description: the rope's restitution when it snaps taut}
coordinates:
  - {name: z1, unit: m, description: the depth of mass 1 below the pulley}
  - {name: z2, unit: m, description: the depth of mass 2 below the pulley}
particles:
  - {name: mass1, mass: m_1, position: [-R, -z1]}
  - {name: mass2, mass: m_2, position: [R, -z2]}
potential: -m_1*g*z1 - m_2*g*z2
unilateral_constraints:
  - {name: rope, f: l - z1 - z2, restitution: e, description: the rope pulls and never pushes}
inputs:
  - {name: F, particle: mass1, force: [0, -F], unit: N, description: downward force on mass 1}
initial_position: [1.5, 1.5]
initial_velocity: [-2.0, 0.0]
