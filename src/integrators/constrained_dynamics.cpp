#include "lagrangian_sim/integrators/constrained_dynamics.h"

#include <stdexcept>

namespace lagrangian_sim
{
ConstrainedAcceleration constrainedDynamics(const Model& model, double t, const State& state, const Input& input)
{
  const Dynamics d = model.dynamics(state, t, input);  // validates the sizes and values
  const int n = model.coordinateCount(), m = model.constraintCount(), s = model.velocityConstraintCount(), rows = m + s;
  ConstrainedAcceleration out;
  out.residuals = Eigen::VectorXd::Zero(m);
  // C = [G; A] and the rate terms [G' q'; gamma], so that the constraints' second (holonomic) or first (velocity)
  // time derivatives along the motion are C q'' + rate = 0.
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(rows, n);
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(rows);
  out.velocity_residuals = Eigen::VectorXd::Zero(rows);
  if (m > 0)
  {
    Eigen::MatrixXd g(m, n);
    Eigen::VectorXd gamma(m);
    model.constraints(state.position.data(), state.velocity.data(), out.residuals.data(), g.data(), gamma.data());
    c.topRows(m) = g;
    rate.head(m) = gamma;
    out.velocity_residuals.head(m) = g * state.velocity;
  }
  if (s > 0)
  {
    Eigen::MatrixXd a(s, n);
    Eigen::VectorXd value(s), gamma(s);
    model.velocityConstraints(state.position.data(), state.velocity.data(), t, value.data(), a.data(), gamma.data(),
                              nullptr);
    c.bottomRows(s) = a;
    rate.tail(s) = gamma;
    out.velocity_residuals.tail(s) = value;
  }
  // multipliers = (C M^-1 C^T)^-1 (-rate - C M^-1 (Q - h)), then q'' = M^-1 (Q - h + C^T multipliers).
  const Eigen::LDLT<Eigen::MatrixXd> mass(d.mass_matrix);
  const Eigen::VectorXd free = mass.solve(d.generalized_force - d.bias);
  out.multipliers = Eigen::VectorXd::Zero(rows);
  if (rows > 0)
  {
    const Eigen::MatrixXd minv_ct = mass.solve(c.transpose());
    const Eigen::MatrixXd schur = c * minv_ct;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(schur);
    if (lu.rank() < rows)
      throw std::invalid_argument(model.description().name + ": the constraints are dependent at this state (rank " +
                                  std::to_string(lu.rank()) + " of " + std::to_string(rows) +
                                  "): the multipliers are not determined");
    out.multipliers = lu.solve(-rate - c * free);
  }
  out.constraint_force = c.transpose() * out.multipliers;
  out.forces = Eigen::VectorXd::Zero(rows);
  if (m > 0)
    model.constraintForces(state.position.data(), out.multipliers.data(), out.forces.data());
  if (s > 0)
    model.velocityConstraintForces(state.position.data(), t, out.multipliers.data() + m, out.forces.data() + m);
  out.acceleration = free + mass.solve(out.constraint_force);
  return out;
}

}  // namespace lagrangian_sim
