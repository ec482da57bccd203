# Pendulum on a cart (cart_pendulum): the node's physical parameters and initial state, loaded into its
# private namespace. Written by `rosrun lagrangian_sim system_info cart_pendulum --config` from the
# parameter table in include/lagrangian_sim/built_in_systems/cart_pendulum.h (scripts/update_config).
# Coordinates: x (m), cart position along the rail (+x); theta (rad), rod angle from the upward vertical, positive toward +x.
cart_mass: 1.0  # m_Q, kg, > 0: mass of the cart
bob_mass: 0.1  # m_p, kg, > 0: mass of the bob
length: 0.5  # l, m, > 0: rod length, pivot to bob
gravity: 9.81  # g, m/s^2, >= 0: gravitational acceleration
initial_position: [0.0, 0.1]  # [x (m), theta (rad)]: released at rest 0.1 rad from the inverted position: it falls, then swings through the hanging position
initial_velocity: [0.0, 0.0]  # [x' (m/s), theta' (rad/s)]
