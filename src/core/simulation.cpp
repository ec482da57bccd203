#include "lagrangian_sim/simulation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
Simulation::Simulation(std::shared_ptr<const Model> model, const IntegratorOptions& options, const State& initial)
    : model_(std::move(model)), options_(options)
{
  if (!model_)
    throw std::invalid_argument("Simulation: no model");
  n_ = model_->dof();
  if (model_->constraintCount() > 0)
    throw std::invalid_argument(
        "Simulation: " + model_->description().name + " keeps " + std::to_string(model_->constraintCount()) +
        " holonomic constraints f(q) = 0, which the ODE integrators (" + integratorTypeNames() + ") cannot hold");
  model_->checkState(initial);
  x_ = Eigen::VectorXd::Zero(dimension());
  scratch_ = x_;
  force_ = Eigen::VectorXd::Zero(n_);
  input_ = model_->zeroInput();
  integrator_ = makeIntegrator(options_, *this);
  load(initial);
}

State Simulation::state() const
{
  return State{x_.head(n_), x_.segment(n_, n_)};
}

Dynamics Simulation::dynamics() const
{
  return model_->dynamics(state(), t_, input_);
}

void Simulation::load(const State& state)
{
  x_.head(n_) = state.position;
  x_.segment(n_, n_) = state.velocity;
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
      model_->stateViolation(t_, x_.data(), x_.data() + n_, next.applied.data(), next.generalized.data());
  if (!why.empty())
    throw std::invalid_argument(model_->description().name + ": the inputs" + describeInputs(next) +
                                " are refused at the current state: " + why);
  input_ = std::move(next);
  restart_ = true;
}

void Simulation::advanceTo(double t)
{
  if (!(t >= t_))
    throw std::invalid_argument("Simulation::advanceTo: time " + std::to_string(t) + " s is before the current time " +
                                std::to_string(t_) + " s");
  if (t == t_)
    return;
  if (restart_)
  {
    integrator_->initialize(t_, x_);
    restart_ = false;
  }
  try
  {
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
  const std::string why = scratch_.allFinite()
                              ? model_->stateViolation(t, scratch_.data(), scratch_.data() + n_, input_.applied.data(),
                                                       input_.generalized.data())
                              : std::string("non-finite state");
  if (!why.empty())
  {
    restart_ = true;
    throw IntegrationError(model_->description().name + ": the state left its domain between t = " +
                           std::to_string(t_) + " s and " + std::to_string(t) + " s: " + why);
  }
  x_ = scratch_;
  t_ = t;
}

void Simulation::setState(const State& state)
{
  model_->checkState(state);
  // Under the inputs held, too: a force that is fine at one state can overflow Q at another (r F at large r).
  const std::string why = model_->stateViolation(t_, state.position.data(), state.velocity.data(),
                                                 input_.applied.data(), input_.generalized.data());
  if (!why.empty())
    throw std::invalid_argument(model_->description().name + ": under the inputs held, " + why);
  load(state);
}

void Simulation::reset(const State& state)
{
  model_->checkState(state);
  x_.setZero();
  t_ = 0.0;
  input_ = model_->zeroInput();
  load(state);
}

void Simulation::firstOrderRhs(double t, const double* x, const double* u, const double* q_direct, double* force,
                               double* xdot) const
{
  double lagrangian = 0.0;
  model_->forwardDynamics(t, x, x + n_, u, q_direct, xdot + n_, force, &lagrangian);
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

std::string Simulation::describeInputs(const Input& input) const
{
  const SystemDescription& d = model_->description();
  std::ostringstream out;
  for (int k = 0; k < input.applied.size(); ++k)
    if (input.applied[k] != 0.0)
      out << " " << d.inputs[k].name << " = " << input.applied[k] << " " << d.inputs[k].unit;
  for (int j = 0; j < input.generalized.size(); ++j)
    if (input.generalized[j] != 0.0)
      out << " Q_" << d.coordinates[j].name << " = " << input.generalized[j];
  return out.str();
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
  msg << " under the inputs" << describeInputs(input_) << " (within bounds without them): an input too large to "
      << "integrate";
  return std::make_exception_ptr(std::invalid_argument(msg.str()));
}

void Simulation::jacobian(double t, const double* x, double* jac)
{
  // d/dx of [q', q'', Q . q', L] from the model's exact derivatives of (q'', Q, L) in (q, q'); W and A appear in no
  // right-hand side, so their columns are zero. d(Q . q')/dq' = (dQ/dq')^T q' + Q.
  const double* u = input_.applied.data();
  const double* q_direct = input_.generalized.data();
  model_->forwardDynamicsDerivatives(t, x, x + n_, u, q_direct, derivatives_);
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

}  // namespace lagrangian_sim
