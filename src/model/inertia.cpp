#include "lagrangian_sim/model/inertia.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace lagrangian_sim
{
namespace
{
// Empty, or why not: the principal moments at least 0 and, if `triangle`, each at most the sum of the other two.
std::string momentsViolation(const std::array<double, 6>& i, bool triangle)
{
  if (!std::all_of(i.begin(), i.end(), [](double v) { return std::isfinite(v); }))
    return "the inertia tensor is not finite";
  Eigen::Matrix3d tensor;
  tensor << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
  // A mass distribution's principal moments are non-negative and each at most the sum of the other two.
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues();
  const double tolerance = 1e-12 * std::max(1e-300, moments.cwiseAbs().maxCoeff());
  if (moments.minCoeff() >= -tolerance && (!triangle || moments[2] <= moments[0] + moments[1] + tolerance))
    return "";
  std::ostringstream msg;
  msg << "the inertia tensor has principal moments " << moments[0] << ", " << moments[1] << ", " << moments[2]
      << " kg m^2, which no body has (they must be at least 0"
      << (triangle ? ", each at most the sum of the other two)" : ")");
  return msg.str();
}
}  // namespace

std::string inertiaViolation(const std::array<double, 6>& i)
{
  return momentsViolation(i, true);
}

std::string inertiaIndefiniteness(const std::array<double, 6>& i)
{
  return momentsViolation(i, false);
}

}  // namespace lagrangian_sim
