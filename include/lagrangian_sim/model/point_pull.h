// A pull on one point of a system, as rviz's interactive markers apply it (gz-sim's apply-force tool, the
// perturbations of MuJoCo's and Drake's viewers): a spring-damper from the point towards a target,
// F = k (target - r) - c J q', its magnitude capped at a maximum, entering the equations through virtual work as
// Q = J^T F (J = dr/dq), like any other applied force; and "hold here", the configuration that puts the point at
// the target.
#pragma once

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
struct PointPull
{
  int point = 0;                                     ///< Model::pointsInWorld's order: particles, then bodies
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< world, m
  double stiffness = 0.0;                            ///< k, N/m
  double damping = 0.0;                              ///< c, N s/m
  double max_force = 0.0;                            ///< N: |F| is capped here, along the uncapped F
};

struct PullForce
{
  Eigen::Vector3d at = Eigen::Vector3d::Zero();     ///< r, the pulled point, world m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< F, world N
  Eigen::VectorXd generalized;                      ///< Q = J^T F, one per coordinate of `model`
};

/// The pull's force at `state` (model's coordinates) and time t. A planar system's F is its x-z part (its y part
/// does no work there). std::out_of_range for a point the model does not have.
PullForce pullForce(const Model& model, const State& state, double t, const PointPull& pull);

/// Where "hold here" puts a system: the configuration reached from q by Levenberg-Marquardt steps on the point's
/// position that puts `point` at `target`, or, where none does (a constraint or the system's shape holds the point
/// off it), a configuration that leaves it nearest (a local minimum of the distance).
struct PointReach
{
  Eigen::VectorXd position;  ///< q
  double miss = 0.0;         ///< |r(q) - target|, m: 0 to rounding where the target is reachable
};
PointReach reachPoint(const Model& model, const Eigen::VectorXd& q, double t, int point, const Eigen::Vector3d& target);

}  // namespace lagrangian_sim
