#include "lagrangian_sim/model/point_pull.h"

#include <algorithm>
#include <cmath>

namespace lagrangian_sim
{
PullForce pullForce(const Model& model, const State& state, double t, const PointPull& pull)
{
  const Model::PointKinematics point = model.pointKinematicsInWorld(state.position, t, pull.point);
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& jacobian = point.jacobian;
  PullForce out;
  out.at = point.at;
  out.force = pull.stiffness * (pull.target - out.at) - pull.damping * (jacobian * state.velocity);
  const double magnitude = out.force.norm();
  if (magnitude > pull.max_force)
    out.force *= pull.max_force / magnitude;
  out.generalized = jacobian.transpose() * out.force;
  return out;
}

PointReach reachPoint(const Model& model, const Eigen::VectorXd& q, double t, int point, const Eigen::Vector3d& target)
{
  const auto at = [&](const Eigen::VectorXd& x)
  { return model.pointsInWorld(x, t).at(static_cast<std::size_t>(point)); };
  PointReach reach{q, (target - at(q)).norm()};
  // Levenberg-Marquardt: Gauss-Newton's quadratic convergence where the target is reachable, and where it is not (the
  // residual then turns orthogonal to J's range, and the least-squares step grows without bound) steps shortened by
  // the damping mu until they descend.
  const Eigen::Index n = q.size();
  double mu = 1e-6;
  for (int iteration = 0; iteration < 1000 && reach.miss > 0.0 && mu < 1e12; ++iteration)
  {
    const Eigen::Vector3d residual = target - at(reach.position);
    const Eigen::MatrixXd jacobian = model.pointJacobianInWorld(reach.position, t, point);
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian + mu * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd next = reach.position + normal.ldlt().solve(jacobian.transpose() * residual);
    const double miss = (target - at(next)).norm();
    if (std::isfinite(miss) && miss < reach.miss)
    {
      reach = PointReach{next, miss};
      mu = std::max(mu / 3.0, 1e-12);
    }
    else
      mu *= 4.0;
  }
  return reach;
}

}  // namespace lagrangian_sim
