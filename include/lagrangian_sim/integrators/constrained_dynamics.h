// The equations of motion with the constraints a model keeps (Model::constraints), and the multipliers that hold
// them: the notes' Lagrange multipliers for dynamics. With L' = L + lambda^T f the Euler-Lagrange equations become
//   M q'' + h = Q + G^T lambda,   G q'' + G' q' = 0   (f'' = 0 along the motion),
// a linear (KKT) system for q'' and lambda at each state. G^T lambda is the generalised constraint force: the rod's
// tension or the rail's normal force that minimal coordinates never show. Velocity (non-holonomic) constraints
// A q' + a0 = 0 (Model::velocityConstraints) add their rows by the Lagrange-d'Alembert principle:
//   M q'' + h = Q + G^T lambda + A^T nu,   A q'' + gamma = 0   (c' = 0 along the motion),
// with their multipliers nu after the lambda. A free function beside the model, as in Pinocchio's constrained
// dynamics.
#pragma once

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
struct ConstrainedAcceleration
{
  Eigen::VectorXd acceleration;  ///< q''
  /// lambda (sign convention of L' = L + lambda^T f), then nu of the velocity constraints
  Eigen::VectorXd multipliers;
  Eigen::VectorXd constraint_force;  ///< G^T lambda + A^T nu, one entry per coordinate
  /// The physical force of each constraint (Model::constraintForces, then Model::velocityConstraintForces), N
  Eigen::VectorXd forces;
  Eigen::VectorXd residuals;           ///< f(q)
  Eigen::VectorXd velocity_residuals;  ///< G q', then A q' + a0 of the velocity constraints
};

/// q'' and lambda at (t, q, q') under `input`. Throws std::invalid_argument on bad sizes or non-finite values, and
/// naming the system when its constraints are dependent at q (C M^-1 C^T singular for C = [G; A]: the multipliers
/// are not determined).
ConstrainedAcceleration constrainedDynamics(const Model& model, double t, const State& state, const Input& input);

}  // namespace lagrangian_sim
