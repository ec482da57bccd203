# The energies of a simulated system at one instant (SI units).
std_msgs/Header header
float64 kinetic     # T, J
float64 potential   # U, J (the U in L = T - U)
float64 total       # E = T + U, J
float64 lagrangian  # L, J
float64 jacobi_integral  # h = p . q' - L, J: conserved whenever L has no explicit t (T + U unless positions or L
                         # depend on t, or a system file adds velocity terms to L)
float64 input_work  # work done by the applied forces Q since the start or the last reset, J
float64 reconfiguration_work  # the jumps of E = T + U at parameter changes (dynamic_reconfigure) since the start or
                              # the last reset, J: E(t) - E(0) = input_work + reconfiguration_work - impact_losses
                              # when L has no t
float64 impact_losses  # the energy the impacts of one-sided constraints took since the start or the last reset, J
float64 action      # integral of L dt since the start or the last reset, J s
