#include "integration_form.h"

#include "dae_form.h"
#include "discrete_form.h"
#include "ode_form.h"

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

void IntegrationForm::advance(double t, double t_out, const Input& input)
{
  try
  {
    if (restart_)
    {
      start(t, input);
      restart_ = false;
    }
    step(t, t_out, input);
  }
  catch (...)
  {
    restart_ = true;  // the held state is the last good one
    throw;
  }
}

std::unique_ptr<IntegrationForm> makeIntegrationForm(const IntegratorOptions& options, const Model& model,
                                                     ModelWorkspace& workspace)
{
  if (options.type == IntegratorType::kVariational)
    return std::make_unique<DiscreteForm>(options, model, workspace);
  if (options.type == IntegratorType::kIda)
    return std::make_unique<DaeForm>(options, model, workspace);
  return std::make_unique<OdeForm>(options, model, workspace);
}

}  // namespace lagrangian_sim
