# An event of a one-sided constraint (a system file's unilateral_constraints): an impact (f reached 0 from above:
# Newton's law with the constraint's restitution), a contact (the impact that ends a converging sequence of impacts
# at rest on the surface, stamped at the sequence's limit), or a release (the contact force reached zero).
std_msgs/Header header  # stamp: the event's time (simulated time under publish_clock)
string constraint       # its name
string kind             # "impact", "contact" or "release"
float64 impulse         # the impulse along grad f, N s per unit of |grad f| (0 for a release)
float64 energy_lost     # the kinetic energy the event took, J (0 for e = 1 and for a release)
