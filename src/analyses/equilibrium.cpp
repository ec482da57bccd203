#include "lagrangian_sim/analyses/equilibrium.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
struct AtRest
{
  Eigen::VectorXd acceleration;  // q''(q, 0)
  double norm = std::numeric_limits<double>::infinity();
  bool defined = false;
};

AtRest atRest(const Model& model, const Eigen::VectorXd& q, const Input& u)
{
  AtRest r;
  const int n = model.coordinateCount();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  if (!q.allFinite() ||
      !model.stateViolation(q.data(), zero.data(), 0.0, u.applied.data(), u.generalized.data()).empty())
    return r;
  r.acceleration.resize(n);
  Eigen::VectorXd force(n);
  double lagrangian = 0.0;
  model.forwardDynamics(q.data(), zero.data(), 0.0, u.applied.data(), u.generalized.data(), r.acceleration.data(),
                        force.data(), &lagrangian);
  r.norm = r.acceleration.lpNorm<Eigen::Infinity>();
  r.defined = std::isfinite(r.norm);
  return r;
}
}  // namespace

Equilibrium findEquilibrium(const Model& model, const Eigen::VectorXd& guess, const Input& input,
                            const EquilibriumOptions& options)
{
  const int n = model.coordinateCount();
  if (model.constraintCount() > 0)  // q''(q, 0) = 0 would ignore the constraint forces
    throw std::invalid_argument(model.description().name + " keeps " + std::to_string(model.constraintCount()) +
                                " constraint(s) f(q) = 0 in its coordinates: its equilibria are stationary points of "
                                "U on f(q) = 0 (the stationary_point tool), not found here in its coordinates");
  if (model.velocityConstraintCount() > 0)  // q''(q, 0) = 0 would ignore the forces A^T nu
    throw std::invalid_argument(model.description().name + " keeps " + std::to_string(model.velocityConstraintCount()) +
                                " velocity constraint(s) A q' + a0 = 0: q''(q, 0) = 0 would ignore their forces");
  model.checkInput(input);
  const Input u{input.applied, input.generalized.size() ? input.generalized : Eigen::VectorXd::Zero(n)};
  if (guess.size() != n)
    throw std::invalid_argument(model.description().name + ": the guess has " + std::to_string(guess.size()) +
                                " entries, expected " + std::to_string(n));
  model.checkState(State{guess, Eigen::VectorXd::Zero(n)});

  Eigen::VectorXd q = guess;
  AtRest r = atRest(model, q, u);
  if (!r.defined)  // defined at rest without the inputs (checkState), but not under them
  {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    std::string why = model.stateViolation(q.data(), zero.data(), 0.0, u.applied.data(), u.generalized.data());
    throw std::invalid_argument(model.description().name + ": the guess " + describeState(model, State{q, zero}) +
                                " under the inputs" + describeInputs(model, u) + ": " +
                                (why.empty() ? "q'' is not finite" : why));
  }
  const double target = options.tolerance * std::max(1.0, r.norm);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  ForwardDynamicsDerivatives d;
  int it = 0;
  // Newton on the net generalised force at rest, F(q) = Q - h(q, 0) = M(q) q''(q, 0) (inverse dynamics' residual at
  // q' = q'' = 0, negated), with its exact Jacobian; steps accepted while |F| falls. |q''| = |M^-1 F| alone has
  // minima where F is not 0 (M varies with q: an arm with a tilted elbow stalls at one), |F| only where dF/dq is
  // singular. The answer is judged by q'' as before.
  InverseDynamics id;
  const auto force = [&](const Eigen::VectorXd& at, bool with_derivatives)
  {
    model.inverseDynamics(at.data(), zero.data(), 0.0, zero.data(), u.applied.data(), u.generalized.data(),
                          with_derivatives, id);
    return id.residual.lpNorm<Eigen::Infinity>();
  };
  double f_norm = force(q, false);
  for (; it < options.max_iterations && r.norm > target; ++it)
  {
    force(q, true);
    // Minimum-norm Newton step: a neutral direction (dF/dq singular along it) is left where it is.
    const Eigen::VectorXd step =
        id.residual_derivatives.leftCols(n).completeOrthogonalDecomposition().solve(-id.residual);
    if (!step.allFinite())
      break;
    double alpha = 1.0, f_trial = f_norm;
    AtRest trial;
    Eigen::VectorXd qt;
    for (int k = 0; k < 40; ++k, alpha *= 0.5)
    {
      qt = q + alpha * step;
      trial = atRest(model, qt, u);
      if (trial.defined && (f_trial = force(qt, false)) < f_norm)
        break;
    }
    if (!(trial.defined && f_trial < f_norm))
      break;
    q = qt;
    r = trial;
    f_norm = f_trial;
  }

  Equilibrium e;
  e.position = q;
  e.potential = model.potentialEnergy(q, 0.0);
  e.residual = r.norm;
  e.iterations = it;
  std::ostringstream msg;
  if (r.norm > target)
  {
    msg << model.description().name << ": no equilibrium found under the inputs" << describeInputs(model, u)
        << ": the acceleration at rest is still " << r.norm << " (SI units) after " << it << " Newton iterations";
    e.message = msg.str();
    return e;
  }
  e.found = true;
  // K = -M dq''/dq at the equilibrium (where Q - h = 0, so the M' q'' term vanishes).
  model.forwardDynamicsDerivatives(q.data(), zero.data(), 0.0, u.applied.data(), u.generalized.data(), d);
  const Dynamics at = model.dynamics(State{q, zero}, 0.0, u);
  const Eigen::MatrixXd stiffness = -at.mass_matrix * d.acceleration.leftCols(n);
  // An answer that is not finite is none: an input so large that the stiffness (or U) overflows at the point found.
  if (!std::isfinite(e.potential) || !stiffness.allFinite())
  {
    e.found = false;
    msg << model.description().name << ": the equilibrium found at " << describeState(model, State{q, zero})
        << " under the inputs" << describeInputs(model, u) << " is not finite there: U = " << e.potential
        << ", the stiffness " << (stiffness.allFinite() ? "finite" : "not finite")
        << " (an input too large for the statics to be represented)";
    e.message = msg.str();
    return e;
  }
  StationaryPoint s;
  classifyStationaryPoint(stiffness, Eigen::MatrixXd::Zero(0, n), options.neutral_tolerance, s);
  e.stiffness_eigenvalues = s.tangent_hessian_eigenvalues;
  e.neutral_directions = s.neutral_directions;
  e.kind = s.kind;
  msg << model.description().name << ": " << toString(e.kind) << " of the potential after " << it
      << " Newton iterations" << (e.stable() ? ", stable" : ", not stable");
  e.message = msg.str();
  return e;
}

}  // namespace lagrangian_sim
