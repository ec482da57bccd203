# The holonomic constraints f_k(q) = 0 of the system's constrained formulation (the particles' Cartesian
# coordinates, every constraint kept) and the forces that hold them, with every sample, in either formulation: in the
# minimal one from the minimal state and its accelerations (the eliminated constraints still carry force).
#
# Sign convention: the constrained Lagrangian is L' = L + sum_k lambda_k f_k(q), so that the equations of motion are
# M q'' + h = Q + G^T lambda with G = df/dq, and G_k^T lambda_k is the force constraint k exerts on the particles.
# Writing a constraint as -f_k flips lambda_k; the physical force does not change.
#
# A system that keeps velocity (non-holonomic) constraints A(q, t) q' + a0(q, t) = 0 lists them after the holonomic
# ones, each with its multiplier nu_k (M q'' + h = Q + G^T lambda + A^T nu: A_k^T nu_k is its force) and its physical
# force (a knife edge's lateral force, a rolling wheel's friction).
Header header
string[] names                # rail, rod (cart_pendulum); mass1_plumb, mass2_plumb, rope (atwood_machine); none
                              # for spring_pendulum
float64[] multipliers         # lambda_k, the raw multipliers (N for these constraints, which are lengths in m)
float64[] forces              # the physical force of each constraint, N: rail = the rail's upward normal force on the
                              # cart; rod = the rod's tension, positive when it pulls the bob toward the pivot,
                              # negative in compression; rope = the rope's tension, positive when taut; massN_plumb =
                              # the horizontal reaction on mass N (+x)
float64[] residuals           # f_k(q), m: how far the state is off each holonomic constraint
float64[] velocity_residuals  # the rows of G q', m/s, then A q' + a0 of each velocity constraint

# The one-sided constraints f_k(q) >= 0 (a system file's unilateral_constraints, a URDF's joint limits), in their
# order: each active while in contact (f = 0, its force pushing), else apart; an impact or a release is published on
# constraint_events.
string[] one_sided_names
bool[] one_sided_active
float64[] one_sided_forces    # the contact's physical force while active (>= 0: it pushes), else 0: along the
                              # constraint's force_direction, or lambda_k |grad f_k| without one; a joint limit's
                              # torque (N m) or force (N)
float64[] one_sided_values    # f_k(q)
