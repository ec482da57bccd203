# What the cart pendulum's controller did with one joint state: published with every force it sends.
Header header
string mode           # balance or swing_up (~mode)
string action         # balancing (LQR), pumping (energy control) or idle (balance mode, outside the capture region)
float64 force         # the force sent on the force topic, N (after saturation)
bool saturated        # the law asked for more than ~max_force
float64 theta         # the rod angle from upright, wrapped to (-pi, pi], rad
float64 energy_error  # the pendulum's energy less its upright value, J: 1/2 m_p l^2 theta'^2 + m_p g l (cos(theta) - 1)
