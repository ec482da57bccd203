// The discrete form (the variational integrator, variational_integrator.h): the discrete Euler-Lagrange equations
// on (q, p) with p = dL/dq'. The held vector keeps q and the q' consistent with p, then W and A as the discrete work
// and the discrete action sum_k L_d; p is kept beside it.
#pragma once

#include <memory>

#include "integration_form.h"

namespace lagrangian_sim
{
class VariationalIntegrator;

class DiscreteForm final : public IntegrationForm
{
public:
  /// Validates `options` (the other forms' integrators validate theirs).
  DiscreteForm(const IntegratorOptions& options, const Model& model, ModelWorkspace& workspace);
  ~DiscreteForm() override;
  void load(const State& state, double t) override;
  void accept() override;
  long evaluations() const override;
  const std::vector<int>& eventsFound() const override { return no_events_; }

private:
  void start(double, const Input&) override {}  // a one-step method: nothing to restart
  double step(double t, double t_out, const Input& input) override;

  std::unique_ptr<VariationalIntegrator> integrator_;
  Eigen::VectorXd momentum_;          ///< p = dL/dq' at the held state
  Eigen::VectorXd pending_momentum_;  ///< p at the end of a step not yet accepted
  std::vector<int> no_events_;
};

}  // namespace lagrangian_sim
