# Inverted pendulum on a cart (README: "Pendulum on a cart"). Loaded into the node's private namespace.
# Coordinates: x (m), cart position along +x; theta (rad), rod angle from the UPWARD vertical, positive toward +x.
cart_mass: 1.0        # m_Q, kg (> 0)
bob_mass: 0.1         # m_p, kg (> 0)
length: 0.5           # l, m, pivot to bob (> 0)
gravity: 9.81         # g, m/s^2 (>= 0)
initial_position: [0.0, 0.1]   # [x (m), theta (rad)]: released 0.1 rad from upright, it falls and swings
initial_velocity: [0.0, 0.0]   # [x' (m/s), theta' (rad/s)]
