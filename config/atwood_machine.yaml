# Atwood's machine (README: "Atwood's machine"). Loaded into the node's private namespace.
# Coordinate: z (m), depth of mass 1 below the pulley, 0 <= z <= rope_length; mass 2 hangs rope_length - z below.
mass1: 1.05           # m_1, kg (> 0)
mass2: 1.0            # m_2, kg (> 0)
rope_length: 3.0      # l, m: the two vertical rope segments together (> 0)
gravity: 9.81         # g, m/s^2 (>= 0)
pulley_radius: 0.1    # R, m: horizontal offset of each rope from the axle (> 0; no effect on the motion)
initial_position: [1.5]        # [z (m)]: halfway down ...
initial_velocity: [-0.8]       # [z' (m/s)]: ... thrown upward; it turns at t = 3.3 s, reaches z = l at 8.2 s
