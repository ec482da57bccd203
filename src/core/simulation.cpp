#include "lagrangian_sim/simulation.h"

#include <stdexcept>

namespace lagrangian_sim
{
Simulation::Simulation(std::shared_ptr<const Model> model, const IntegratorOptions& options, const State& initial)
    : model_(std::move(model)), options_(options)
{
  if (!model_)
    throw std::invalid_argument("Simulation: no model");
  n_ = model_->dof();
  model_->checkState(initial);
  x_ = Eigen::VectorXd::Zero(2 * n_ + 2);
  scratch_ = x_;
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
  // where no evaluation is singular but the polar description stops meaning what it says): refuse that step.
  const std::string why = model_->domainViolation(scratch_.data());
  if (!why.empty() || !scratch_.allFinite())
  {
    restart_ = true;
    throw IntegrationError(model_->description().name +
                           ": the state left its domain between t = " + std::to_string(t_) + " s and " +
                           std::to_string(t) + " s: " + (why.empty() ? std::string("non-finite state") : why));
  }
  x_ = scratch_;
  t_ = t;
}

void Simulation::setState(const State& state)
{
  model_->checkState(state);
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

void Simulation::rhs(double t, const double* x, double* xdot)
{
  model_->stateDerivative(t, x, input_.applied.data(), input_.generalized.data(), xdot);
}

void Simulation::jacobian(double t, const double* x, double* jac)
{
  model_->stateJacobian(t, x, input_.applied.data(), input_.generalized.data(), jac);
}

}  // namespace lagrangian_sim
