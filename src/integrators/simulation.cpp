#include "lagrangian_sim/integrators/simulation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "variational_integrator.h"

namespace lagrangian_sim
{
Simulation::Simulation(std::shared_ptr<const Model> model, const IntegratorOptions& options, const State& initial)
    : Simulation(Formulations{model, model && model->keepsConstraints() ? model : nullptr, {}}, Formulation::kMinimal,
                 options, initial)
{
}

Simulation::Simulation(const Formulations& models, Formulation which, const IntegratorOptions& options,
                       const State& initial, double start_time)
{
  if (!std::isfinite(start_time))
    throw std::invalid_argument("Simulation: the start time " + std::to_string(start_time) + " s is not finite");
  build(models, which, options);
  minimal_->checkState(initial);
  t_ = start_time;
  minimal_state_ = initial;
  const State start = integratedFrom(initial);
  model_->checkState(start);
  load(start);
}

void Simulation::build(const Formulations& models, Formulation which, const IntegratorOptions& options)
{
  minimal_ = models.minimal;
  constrained_ = models.constrained;
  formulation_ = which;
  options_ = options;
  if (!minimal_ || (which == Formulation::kConstrained && !constrained_))
    throw std::invalid_argument("Simulation: no model for the " + std::string(toString(which)) + " formulation");
  model_ = which == Formulation::kConstrained ? constrained_ : minimal_;
  workspace_ = model_->makeWorkspace();
  n_ = model_->coordinateCount();
  m_ = model_->constraintCount();
  s_ = model_->velocityConstraintCount();
  dae_ = options_.type == IntegratorType::kIda;
  if (m_ > 0 && !dae_ && options_.type != IntegratorType::kVariational)
    throw std::invalid_argument(
        "Simulation: " + model_->description().name + " keeps " + std::to_string(m_) +
        " holonomic constraints f(q) = 0, which the ODE integrators ('cvode_adams', 'cvode_bdf' or 'rk4') cannot hold: "
        "use 'ida' or 'variational'");
  if (s_ > 0 && !dae_)
    throw std::invalid_argument(
        "Simulation: " + model_->description().name + " keeps " + std::to_string(s_) +
        " velocity constraints A q' + a0 = 0, which only 'ida' holds: the ODE integrators cannot, and the "
        "variational integrator rests on Hamilton's principle, which needs independent variations of every "
        "coordinate (a non-holonomic system's motion is not a stationary path of the action)");
  x_ = Eigen::VectorXd::Zero(dimension());
  scratch_ = x_;
  yp_ = x_;
  force_ = Eigen::VectorXd::Zero(n_);
  g_ = Eigen::MatrixXd::Zero(m_, n_);
  f_ = Eigen::VectorXd::Zero(m_);
  hessians_ = Eigen::VectorXd::Zero(m_ * n_ * n_);
  a_ = c_dq_ = Eigen::MatrixXd::Zero(s_, n_);
  c_ = Eigen::VectorXd::Zero(s_);
  a_derivatives_ = Eigen::VectorXd::Zero(s_ * n_ * n_);
  constraint_info_.clear();
  if (constrained_)
  {
    const SystemDescription& d = constrained_->description();
    constraint_info_ = d.constraints;
    constraint_info_.insert(constraint_info_.end(), d.velocity_constraints.begin(), d.velocity_constraints.end());
  }
  input_ = model_->zeroInput();
  integrator_.reset();
  dae_integrator_.reset();
  variational_.reset();
  if (options_.type == IntegratorType::kVariational)
  {
    options_.validate();
    variational_ = std::make_unique<VariationalIntegrator>(options_, *model_);
  }
  else if (dae_)
    dae_integrator_ = makeDaeIntegrator(options_, *this);
  else
    integrator_ = makeIntegrator(options_, *this);
}

void Simulation::reconfigure(const Formulations& models, const IntegratorOptions& options)
{
  const State s = state();
  // Everything is judged on a simulation restarted here first, so that a refused change leaves this one as it was.
  Simulation restarted(models, formulation_, options, s, t_);
  if (restarted.n_ != n_ || restarted.m_ != m_ || restarted.s_ != s_ ||
      restarted.minimal_->coordinateCount() != minimal_->coordinateCount())
    throw std::invalid_argument(model_->description().name +
                                ": a reconfiguration keeps the coordinates and constraints; the new model has " +
                                std::to_string(restarted.n_) + " coordinates and " + std::to_string(restarted.m_) +
                                " constraints, this one " + std::to_string(n_) + " and " + std::to_string(m_));
  const Input held = input_;
  restarted.setInput(held);  // the held inputs must be valid at this state under the new model too
  const Dynamics before = dynamics();
  const double work = inputWork(), action_so_far = action(), t = t_;
  const double reconfiguration_work = reconfiguration_work_;
  build(models, formulation_, options);
  t_ = t;
  minimal_state_ = s;
  input_ = held;
  load(integratedFrom(s));
  work_before_ = work;
  action_before_ = action_so_far;
  const Dynamics after = dynamics();
  reconfiguration_work_ = reconfiguration_work + (after.kinetic_energy + after.potential_energy) -
                          (before.kinetic_energy + before.potential_energy);
}

State Simulation::integratedFrom(const State& state) const
{
  return model_ == minimal_ ? state : constrainedState(*minimal_, state);
}

State Simulation::state() const
{
  return model_ == minimal_ ? integratedState() : minimal_state_;
}

State Simulation::integratedState() const
{
  return State{x_.head(n_), x_.segment(n_, n_)};
}

Simulation::~Simulation() = default;

long Simulation::rhsEvaluations() const
{
  if (variational_)
    return variational_->evaluations();
  return integrator_ ? integrator_->rhsEvaluations() : dae_integrator_->residualEvaluations();
}

Dynamics Simulation::dynamics() const
{
  if (model_ == minimal_)
    return model_->dynamics(state(), t_, input_);
  const State s = state();
  return minimal_->dynamics(s, t_,
                            Input{input_.applied, minimalGeneralizedForce(*minimal_, s.position, input_.generalized)});
}

const std::vector<ConstraintInfo>& Simulation::constraints() const
{
  return constraint_info_;
}

ConstrainedAcceleration Simulation::constraintForces() const
{
  if (!constrained_ || model_ == constrained_)  // no constraints (empty vectors), or the integrated ones
    return constrainedDynamics(*model_, t_, integratedState(), input_);
  return constraintForcesAt(state(), input_);
}

ConstrainedAcceleration Simulation::constraintForcesAt(const State& state, const Input& input) const
{
  if (!constrained_)
    return constrainedDynamics(*model_, t_, integratedFrom(state), model_->zeroInput());  // empty vectors
  if (constrained_ == minimal_)
    return constrainedDynamics(*minimal_, t_, state, input);
  // From the minimal state: the same particles, moving the same way, under the same applied forces. A direct
  // generalised force of the minimal coordinates loads no constraint when it is spread over the particles in
  // proportion to their masses (F_i = m_i J_i M^-1 Q: then G M_p^-1 F = G J M^-1 Q = 0, since G J = 0), which is the
  // distribution these forces assume.
  const Input cartesian{input.applied, Eigen::VectorXd::Zero(constrained_->coordinateCount())};
  return constrainedDynamics(*constrained_, t_, constrainedState(*minimal_, state), cartesian);
}

void Simulation::load(const State& state)
{
  x_.head(n_) = state.position;
  x_.segment(n_, n_) = state.velocity;
  if (dae_)
    x_.tail(2 * m_ + s_).setZero();
  if (variational_)
  {
    momentum_ = variational_->momentum(state.position, state.velocity, t_);
    variational_->restart();
  }
  restart_ = true;
}

void Simulation::setInput(const Input& input)
{
  model_->checkInput(input);
  Input next{input.applied, input.generalized.size() ? input.generalized : Eigen::VectorXd::Zero(n_)};
  if (next.applied == input_.applied && next.generalized == input_.generalized)
    return;
  // Finite inputs can still overflow Q = sum_i F_i . dr_i/dq_j (1e308 N times a lever arm): judge the held state
  // under the new inputs here, where they enter, so that no published generalised force is infinite.
  const std::string why =
      model_->stateViolation(*workspace_, x_.data(), x_.data() + n_, t_, next.applied.data(), next.generalized.data());
  if (!why.empty())
    throw std::invalid_argument(model_->description().name + ": the inputs" + describeInputs(*model_, next) +
                                " are refused at the current state: " + why);
  input_ = std::move(next);
  restart_ = true;
}

void Simulation::start()
{
  if (variational_)
    return;  // a one-step method: nothing to restart
  if (!dae_)
  {
    integrator_->initialize(t_, x_);
    return;
  }
  try
  {
    consistentDerivative(x_, yp_);
  }
  catch (const std::exception& e)
  {
    throw IntegrationError(model_->description().name + ": no consistent initial values at t = " + std::to_string(t_) +
                           " s: " + e.what());
  }
  dae_integrator_->initialize(t_, x_, yp_);
}

void Simulation::advanceTo(double t)
{
  if (!(t >= t_))
    throw std::invalid_argument("Simulation::advanceTo: time " + std::to_string(t) + " s is before the current time " +
                                std::to_string(t_) + " s");
  if (t == t_)
    return;
  try
  {
    if (restart_)
    {
      start();
      restart_ = false;
    }
    if (variational_)
    {
      Eigen::VectorXd q = x_.head(n_), p = momentum_;
      double work = x_[2 * n_], action = x_[2 * n_ + 1];
      variational_->advance(t_, t, input_, x_.segment(n_, n_), q, p, work, action);
      scratch_.head(n_) = q;
      scratch_.segment(n_, n_) = x_.segment(n_, n_);  // Newton's guess
      variational_->velocity(q, p, t, scratch_.segment(n_, n_));
      scratch_[2 * n_] = work;
      scratch_[2 * n_ + 1] = action;
      pending_momentum_ = p;
    }
    else if (dae_)
      dae_integrator_->advance(t, scratch_);
    else
      integrator_->advance(t, scratch_);
  }
  catch (...)
  {
    restart_ = true;  // x_ and t_ still hold the last good state
    throw;
  }
  // An integrator can carry the state smoothly out of the coordinates' domain (the spring pendulum through r = 0,
  // where no evaluation is singular but the polar description stops meaning what it says), or to where the equations
  // lose their precision: refuse that step with the same judgement as a state that is set (Model::stateViolation),
  // so that the held state is always one whose equations can be evaluated.
  std::string why = scratch_.allFinite() ? model_->stateViolation(*workspace_, scratch_.data(), scratch_.data() + n_, t,
                                                                  input_.applied.data(), input_.generalized.data())
                                         : std::string("non-finite state");
  State minimal;
  if (why.empty() && model_ != minimal_)
  {
    try
    {
      const Eigen::VectorXd guess = minimal_state_.position + (t - t_) * minimal_state_.velocity;
      minimal = minimalState(*minimal_, State{scratch_.head(n_), scratch_.segment(n_, n_)}, guess);
    }
    catch (const std::invalid_argument& e)
    {
      why = e.what();
    }
  }
  if (!why.empty())
  {
    restart_ = true;
    throw IntegrationError(model_->description().name + ": the state left its domain between t = " +
                           std::to_string(t_) + " s and " + std::to_string(t) + " s: " + why);
  }
  x_ = scratch_;
  t_ = t;
  if (variational_)
    momentum_ = pending_momentum_;
  if (model_ != minimal_)
    minimal_state_ = minimal;
}

void Simulation::setState(const State& state)
{
  minimal_->checkState(state);
  const State integrated = integratedFrom(state);
  model_->checkState(integrated);
  // Under the inputs held, too: a force that is fine at one state can overflow Q at another (r F at large r).
  const std::string why = model_->stateViolation(*workspace_, integrated.position.data(), integrated.velocity.data(),
                                                 t_, input_.applied.data(), input_.generalized.data());
  if (!why.empty())
    throw std::invalid_argument(model_->description().name + ": under the inputs held, " + why);
  load(integrated);  // time, work and action go on
  minimal_state_ = state;
}

void Simulation::reset(const State& state)
{
  minimal_->checkState(state);
  const State integrated = integratedFrom(state);
  model_->checkState(integrated);
  x_.setZero();
  t_ = 0.0;
  reconfiguration_work_ = work_before_ = action_before_ = 0.0;
  input_ = model_->zeroInput();
  load(integrated);
  minimal_state_ = state;
}

void Simulation::firstOrderRhs(double t, const double* x, const double* u, const double* q_direct, double* force,
                               double* xdot) const
{
  double lagrangian = 0.0;
  model_->forwardDynamics(*workspace_, x, x + n_, t, u, q_direct, xdot + n_, force, &lagrangian);
  double power = 0.0;
  for (int j = 0; j < n_; ++j)
  {
    xdot[j] = x[n_ + j];
    power += force[j] * x[n_ + j];
  }
  xdot[2 * n_] = power;
  xdot[2 * n_ + 1] = lagrangian;
}

void Simulation::rhs(double t, const double* x, double* xdot)
{
  firstOrderRhs(t, x, input_.applied.data(), input_.generalized.data(), force_.data(), xdot);
  const int size = dimension();
  for (int i = 0; i < size; ++i)
    if (!(std::abs(xdot[i]) <= kMaxDerivative))
      std::rethrow_exception(nonFiniteDerivative(t, x, i, xdot[i]));
}

std::exception_ptr Simulation::nonFiniteDerivative(double t, const double* x, int entry, double value) const
{
  // Which input made it so: with every input zero, is the right-hand side within bounds at the same (t, x)? Then no
  // smaller step can help (an overflowing force, say 1e308 N): a plain error that stops the solver at once, naming
  // the inputs. Otherwise the state itself is where f is undefined: std::domain_error, which lets CVODE try a
  // smaller step.
  const int size = dimension();
  Eigen::VectorXd unforced(size);
  const Input zero = model_->zeroInput();
  Eigen::VectorXd force(n_);
  firstOrderRhs(t, x, zero.applied.data(), zero.generalized.data(), force.data(), unforced.data());
  const SystemDescription& d = model_->description();
  const char* what = entry < 2 * n_ ? (entry < n_ ? "q'" : "q''") : (entry == 2 * n_ ? "the input power" : "L");
  std::ostringstream msg;
  msg << d.name << ": " << what << " = " << value << " is not finite or beyond " << kMaxDerivative
      << " in magnitude at t = " << t << " s";
  if (!(unforced.cwiseAbs().maxCoeff() <= kMaxDerivative))
    return std::make_exception_ptr(std::domain_error(msg.str()));
  msg << " under the inputs" << describeInputs(*model_, input_)
      << " (within bounds without them): an input too large to "
      << "integrate";
  return std::make_exception_ptr(std::invalid_argument(msg.str()));
}

void Simulation::jacobian(double t, const double* x, double* jac)
{
  // d/dx of [q', q'', Q . q', L] from the model's exact derivatives of (q'', Q, L) in (q, q'); W and A appear in no
  // right-hand side, so their columns are zero. d(Q . q')/dq' = (dQ/dq')^T q' + Q.
  const double* u = input_.applied.data();
  const double* q_direct = input_.generalized.data();
  model_->forwardDynamicsDerivatives(*workspace_, x, x + n_, t, u, q_direct, derivatives_);
  const int size = dimension();
  Eigen::Map<Eigen::MatrixXd> J(jac, size, size);
  J.setZero();
  for (int c = 0; c < 2 * n_; ++c)
  {
    double power = c >= n_ ? derivatives_.generalized_force_value[c - n_] : 0.0;
    for (int j = 0; j < n_; ++j)
    {
      J(n_ + j, c) = derivatives_.acceleration(j, c);
      power += derivatives_.generalized_force(j, c) * x[n_ + j];
    }
    if (c >= n_)
      J(c - n_, c) = 1.0;
    J(2 * n_, c) = power;
    J(2 * n_ + 1, c) = derivatives_.lagrangian[c];
  }
}

void Simulation::differentialEntries(double* id) const
{
  const int size = dimension();
  for (int i = 0; i < size; ++i)
    id[i] = i < 2 * n_ + 2 ? 1.0 : 0.0;
}

void Simulation::consistentDerivative(Eigen::VectorXd& y, Eigen::VectorXd& yp) const
{
  // On f = 0, G q' = 0 and A q' + a0 = 0 (the state was set from a minimal one, or is where IDA left it): q' = v, v',
  // lambda and nu from the KKT system (constrainedDynamics), W' = Q . v, A' = L, and mu = 0.
  const State s{y.head(n_), y.segment(n_, n_)};
  const ConstrainedAcceleration c = constrainedDynamics(*model_, t_, s, input_);
  const Dynamics d = model_->dynamics(s, t_, input_);
  yp.setZero(dimension());
  yp.head(n_) = s.velocity;
  yp.segment(n_, n_) = c.acceleration;
  yp[2 * n_] = d.generalized_force.dot(s.velocity);
  yp[2 * n_ + 1] = d.lagrangian;
  y.segment(2 * n_ + 2, m_) = c.multipliers.head(m_);
  y.segment(2 * n_ + 2 + m_, m_).setZero();
  y.tail(s_) = c.multipliers.tail(s_);
}

void Simulation::residual(double t, const double* y, const double* yp, double* r)
{
  const double* q = y;
  const double* v = y + n_;
  const double* lambda = y + 2 * n_ + 2;
  const double* mu = lambda + m_;
  const double* nu = mu + m_;
  model_->inverseDynamics(*workspace_, q, v, t, yp + n_, input_.applied.data(), input_.generalized.data(), false,
                          inverse_);
  if (m_ > 0)
    model_->constraints(*workspace_, q, nullptr, f_.data(), g_.data(), nullptr);
  if (s_ > 0)
    model_->velocityConstraints(*workspace_, q, v, t, c_.data(), a_.data(), nullptr, nullptr);
  double power = 0.0;
  for (int j = 0; j < n_; ++j)
  {
    double rq = yp[j] - v[j], rv = inverse_.residual[j];
    for (int k = 0; k < m_; ++k)
    {
      rq -= g_(k, j) * mu[k];
      rv -= g_(k, j) * lambda[k];
    }
    for (int k = 0; k < s_; ++k)
      rv -= a_(k, j) * nu[k];
    r[j] = rq;
    r[n_ + j] = rv;
    power += inverse_.generalized_force[j] * v[j];
  }
  r[2 * n_] = yp[2 * n_] - power;
  r[2 * n_ + 1] = yp[2 * n_ + 1] - inverse_.lagrangian;
  for (int k = 0; k < m_; ++k)
  {
    double gv = 0.0;
    for (int j = 0; j < n_; ++j)
      gv += g_(k, j) * v[j];
    r[2 * n_ + 2 + k] = gv;
    r[2 * n_ + 2 + m_ + k] = f_[k];
  }
  for (int k = 0; k < s_; ++k)
    r[2 * n_ + 2 + 2 * m_ + k] = c_[k];
  const int size = dimension();
  for (int i = 0; i < size; ++i)
    if (!(std::abs(r[i]) <= kMaxDerivative))
      throw std::domain_error(model_->description().name + ": the residual of the constrained equations is " +
                              std::to_string(r[i]) + " at t = " + std::to_string(t) + " s");
}

void Simulation::jacobian(double t, const double* y, const double* yp, double cj, double* jac)
{
  // dF/dy + cj dF/dy' of residual() block by block, from the model's exact derivatives: d tau/d(q, v) and M, the
  // constraints' Hessians for d(G^T lambda)/dq, d(G^T mu)/dq and d(G v)/dq.
  const double* v = y + n_;
  const double* lambda = y + 2 * n_ + 2;
  const double* mu = lambda + m_;
  const double* nu = mu + m_;
  model_->inverseDynamics(*workspace_, y, v, t, yp + n_, input_.applied.data(), input_.generalized.data(), true,
                          inverse_);
  if (m_ > 0)
  {
    model_->constraints(*workspace_, y, nullptr, nullptr, g_.data(), nullptr);
    model_->constraintHessians(*workspace_, y, hessians_.data());
  }
  if (s_ > 0)
  {
    model_->velocityConstraints(*workspace_, y, v, t, nullptr, a_.data(), nullptr, c_dq_.data());
    model_->velocityConstraintCoefficientDerivatives(*workspace_, y, t, a_derivatives_.data());
  }
  const int size = dimension();
  const int w = 2 * n_, a = 2 * n_ + 1, l0 = 2 * n_ + 2, m0 = l0 + m_, n0 = m0 + m_;
  Eigen::Map<Eigen::MatrixXd> J(jac, size, size);
  J.setZero();
  const auto hessian = [&](int k, int i, int j) { return hessians_[k * n_ * n_ + j * n_ + i]; };
  for (int j = 0; j < n_; ++j)
  {
    J(j, j) += cj;
    J(j, n_ + j) = -1.0;
    for (int i = 0; i < n_; ++i)
    {
      double dq_mu = 0.0, dq_lambda = 0.0;
      for (int k = 0; k < m_; ++k)
      {
        dq_mu += mu[k] * hessian(k, j, i);
        dq_lambda += lambda[k] * hessian(k, j, i);
      }
      for (int k = 0; k < s_; ++k)
        dq_lambda += nu[k] * a_derivatives_[k * n_ * n_ + i * n_ + j];  // d(A^T nu)_j/dq_i
      J(j, i) -= dq_mu;
      J(n_ + j, i) = inverse_.residual_derivatives(j, i) - dq_lambda;
      J(n_ + j, n_ + i) = inverse_.residual_derivatives(j, n_ + i) + cj * inverse_.mass_matrix(j, i);
    }
    for (int k = 0; k < m_; ++k)
    {
      J(j, m0 + k) = -g_(k, j);
      J(n_ + j, l0 + k) = -g_(k, j);
    }
    for (int k = 0; k < s_; ++k)
      J(n_ + j, n0 + k) = -a_(k, j);
  }
  for (int i = 0; i < 2 * n_; ++i)
  {
    double power = i >= n_ ? inverse_.generalized_force[i - n_] : 0.0;
    for (int j = 0; j < n_; ++j)
      power += inverse_.generalized_force_derivatives(j, i) * v[j];
    J(w, i) = -power;
    J(a, i) = -inverse_.lagrangian_derivatives[i];
  }
  J(w, w) = cj;
  J(a, a) = cj;
  for (int k = 0; k < m_; ++k)
    for (int i = 0; i < n_; ++i)
    {
      double d_gv = 0.0;
      for (int j = 0; j < n_; ++j)
        d_gv += hessian(k, j, i) * v[j];
      J(l0 + k, i) = d_gv;
      J(l0 + k, n_ + i) = g_(k, i);
      J(m0 + k, i) = g_(k, i);
    }
  for (int k = 0; k < s_; ++k)
    for (int i = 0; i < n_; ++i)
    {
      J(n0 + k, i) = c_dq_(k, i);
      J(n0 + k, n_ + i) = a_(k, i);
    }
}

}  // namespace lagrangian_sim
