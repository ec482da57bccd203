// Whether a tensor is a rigid body's inertia: the one check of every front end (bodies in system files, kinematic
// trees, URDF). Plain C++, in the core.
#pragma once

#include <array>
#include <string>

namespace lagrangian_sim
{
/// Empty if the symmetric tensor {ixx, iyy, izz, ixy, ixz, iyz} (URDF's names: the entries I_xy and the rest, not
/// their negatives) is some mass distribution's inertia about a point: finite, its principal moments at least 0 and
/// each at most the sum of the other two (to 1e-12 of the largest). Otherwise why not, with the principal moments,
/// e.g. "the inertia tensor has principal moments 0.1, 0.1, 0.5 kg m^2, which no body has (...)".
std::string inertiaViolation(const std::array<double, 6>& inertia);
/// The weaker check the dynamics needs: empty if the tensor is finite and positive semidefinite (its principal
/// moments at least 0, to 1e-12 of the largest), whether or not a body could have it. A URDF's tensor that passes
/// this but not inertiaViolation (CAD exports often break the triangle inequality by rounding) is simulated as
/// given, with a warning, as KDL and Gazebo take it.
std::string inertiaIndefiniteness(const std::array<double, 6>& inertia);

}  // namespace lagrangian_sim
