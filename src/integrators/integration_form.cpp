#include "integration_form.h"

#include "dae_form.h"
#include "discrete_form.h"
#include "ode_form.h"

#include <stdexcept>

namespace lagrangian_sim
{
IntegrationForm::IntegrationForm(const Model& model, ModelWorkspace& workspace, int size)
    : model_(model),
      workspace_(workspace),
      n_(model.coordinateCount()),
      x_(Eigen::VectorXd::Zero(size)),
      pending_(Eigen::VectorXd::Zero(size))
{
}

void IntegrationForm::setContactAcceleration(ContactAcceleration)
{
  throw std::invalid_argument("one-sided constraints are held by the ODE form only ('cvode_adams', 'cvode_bdf')");
}

State IntegrationForm::state() const
{
  return State{x_.head(n_), x_.segment(n_, n_)};
}

void IntegrationForm::load(const State& state, double)
{
  x_.head(n_) = state.position;
  x_.segment(n_, n_) = state.velocity;
  restart_ = true;
}

double IntegrationForm::advance(double t, double t_out, const Input& input)
{
  try
  {
    if (restart_)
    {
      start(t, input);
      restart_ = false;
    }
    return step(t, t_out, input);
  }
  catch (...)
  {
    restart_ = true;  // the held state is the last good one
    throw;
  }
}

std::unique_ptr<IntegrationForm> makeIntegrationForm(const IntegratorOptions& options, const Model& model,
                                                     ModelWorkspace& workspace, const EventFunctions& events)
{
  if (options.type == IntegratorType::kVariational)
  {
    if (events.count > 0)
      throw std::invalid_argument(
          "integrator 'variational' locates no events: its steps are of fixed length, and a step that meets a "
          "one-sided constraint needs a variational collision integrator (Fetecau, Marsden, Ortiz and West 2003), "
          "which this package does not have; use 'cvode_adams', 'cvode_bdf' or 'ida'");
    return std::make_unique<DiscreteForm>(options, model, workspace);
  }
  if (options.type == IntegratorType::kIda)
    return std::make_unique<DaeForm>(options, model, workspace, events);
  return std::make_unique<OdeForm>(options, model, workspace, events);
}

}  // namespace lagrangian_sim
