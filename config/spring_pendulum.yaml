# Spring pendulum (spring_pendulum): the node's physical parameters and initial state, loaded into its
# private namespace. Written by `rosrun lagrangian_sim system_info spring_pendulum --config` from the
# parameter table in include/lagrangian_sim/built_in_systems/spring_pendulum.h (scripts/update_config).
# Coordinates: r (m), distance of the bead from the pivot (> 0); theta (rad), rod angle from the downward vertical, positive toward +x.
mass: 1.0  # m, kg, > 0: mass of the bead
stiffness: 20.0  # k, N/m, > 0: spring stiffness
rest_length: 0.0  # r_0, m, >= 0: spring rest length (0 in the notes)
gravity: 9.81  # g, m/s^2, >= 0: gravitational acceleration
spring_model: potential  # 'potential' or 'applied_force': the spring in U, or as the applied force Q_r = -k (r - r_0) (the notes' two formulations)
initial_position: [1.0, 0.5]  # [r (m), theta (rad)]: stretched and swung out: radial and angular oscillations together
initial_velocity: [0.0, 0.0]  # [r' (m/s), theta' (rad/s)]
