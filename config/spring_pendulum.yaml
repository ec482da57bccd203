# Spring pendulum (README: "Spring pendulum"). Loaded into the node's private namespace.
# Coordinates: r (m, > 0), bead distance from the pivot; theta (rad), rod angle from the DOWNWARD vertical.
mass: 1.0             # m, kg (> 0)
stiffness: 20.0       # k, N/m (> 0)
rest_length: 0.0      # r_0, m (>= 0; the notes take 0)
gravity: 9.81         # g, m/s^2 (>= 0)
spring_model: potential        # 'potential' (spring in U) or 'applied_force' (Q_r = -k (r - r_0)): same motion
initial_position: [1.0, 0.5]   # [r (m), theta (rad)]
initial_velocity: [0.0, 0.0]   # [r' (m/s), theta' (rad/s)]
