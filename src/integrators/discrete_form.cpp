#include "discrete_form.h"

#include "variational_integrator.h"

namespace lagrangian_sim
{
namespace
{
const IntegratorOptions& validated(const IntegratorOptions& options)
{
  options.validate();
  return options;
}
}  // namespace

DiscreteForm::DiscreteForm(const IntegratorOptions& options, const Model& model, ModelWorkspace& workspace)
    : IntegrationForm(model, workspace, 2 * model.coordinateCount() + 2),
      integrator_(std::make_unique<VariationalIntegrator>(validated(options), model))
{
}

DiscreteForm::~DiscreteForm() = default;

long DiscreteForm::evaluations() const
{
  return integrator_->evaluations();
}

void DiscreteForm::load(const State& state, double t)
{
  IntegrationForm::load(state, t);
  momentum_ = integrator_->momentum(state.position, state.velocity, t);
  integrator_->restart();
}

double DiscreteForm::step(double t, double t_out, const Input& input)
{
  Eigen::VectorXd q = x_.head(n_), p = momentum_;
  double work = x_[2 * n_], action = x_[2 * n_ + 1];
  integrator_->advance(t, t_out, input, x_.segment(n_, n_), q, p, work, action);
  pending_.head(n_) = q;
  pending_.segment(n_, n_) = x_.segment(n_, n_);  // Newton's guess
  integrator_->velocity(q, p, t_out, pending_.segment(n_, n_));
  pending_[2 * n_] = work;
  pending_[2 * n_ + 1] = action;
  pending_momentum_ = p;
  return t_out;
}

void DiscreteForm::accept()
{
  IntegrationForm::accept();
  momentum_ = pending_momentum_;
}

}  // namespace lagrangian_sim
