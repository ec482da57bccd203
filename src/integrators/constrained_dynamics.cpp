#include "lagrangian_sim/integrators/constrained_dynamics.h"

#include <stdexcept>

namespace lagrangian_sim
{
ConstrainedAcceleration constrainedDynamics(const Model& model, double t, const State& state, const Input& input)
{
  const Dynamics d = model.dynamics(state, t, input);  // validates the sizes and values
  const int n = model.dof(), m = model.constraintCount();
  ConstrainedAcceleration out;
  out.residuals = Eigen::VectorXd::Zero(m);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd gamma = Eigen::VectorXd::Zero(m);  // G' q'
  if (m > 0)
    model.constraints(state.position.data(), state.velocity.data(), out.residuals.data(), g.data(), gamma.data());
  out.velocity_residuals = g * state.velocity;
  // lambda = (G M^-1 G^T)^-1 (-G' q' - G M^-1 (Q - h)), then q'' = M^-1 (Q - h + G^T lambda).
  const Eigen::LDLT<Eigen::MatrixXd> mass(d.mass_matrix);
  const Eigen::VectorXd free = mass.solve(d.generalized_force - d.bias);
  out.multipliers = Eigen::VectorXd::Zero(m);
  if (m > 0)
  {
    const Eigen::MatrixXd minv_gt = mass.solve(g.transpose());
    const Eigen::MatrixXd schur = g * minv_gt;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(schur);
    if (lu.rank() < m)
      throw std::invalid_argument(model.description().name + ": the constraints are dependent at this state (rank " +
                                  std::to_string(lu.rank()) + " of " + std::to_string(m) +
                                  "): the multipliers are not determined");
    out.multipliers = lu.solve(-gamma - g * free);
  }
  out.constraint_force = g.transpose() * out.multipliers;
  out.forces = Eigen::VectorXd::Zero(m);
  if (m > 0)
    model.constraintForces(state.position.data(), out.multipliers.data(), out.forces.data());
  out.acceleration = free + mass.solve(out.constraint_force);
  return out;
}

}  // namespace lagrangian_sim
