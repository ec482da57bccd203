# Atwood's machine (atwood_machine): the node's physical parameters and initial state, loaded into its
# private namespace. Written by `rosrun lagrangian_sim system_info atwood_machine --config` from the
# parameter table in include/lagrangian_sim/built_in_systems/atwood_machine.h (scripts/update_config).
# Coordinates: z (m), depth of mass 1 below the pulley.
mass1: 1.05  # m_1, kg, > 0: mass 1 (coordinate z)
mass2: 1.0  # m_2, kg, > 0: mass 2
rope_length: 3.0  # l, m, > 0: length of the two vertical rope segments
gravity: 9.81  # g, m/s^2, >= 0: gravitational acceleration
pulley_radius: 0.1  # R, m, > 0: pulley radius: horizontal offset of each rope from the axle
initial_position: [1.5]  # [z (m)]: mass 1 starts halfway down, thrown upward: it rises for 3.3 s, turns 0.16 m below the pulley and falls to the end of the rope at t = 8.2 s
initial_velocity: [-0.8]  # [z' (m/s)]
