// The ODE form (CVODE, RK4): x = [q, q', W, A] with x' = [q', q'', Q . q', L] (integration_form.h).
#pragma once

#include <exception>
#include <memory>

#include "integration_form.h"

namespace lagrangian_sim
{
class OdeForm final : public IntegrationForm, private OdeSystem
{
public:
  /// `events` must outlive the form.
  OdeForm(const IntegratorOptions& options, const Model& model, ModelWorkspace& workspace,
          const EventFunctions& events);
  long evaluations() const override { return integrator_->rhsEvaluations(); }
  const std::vector<int>& eventsFound() const override { return integrator_->eventsFound(); }
  void setContactAcceleration(ContactAcceleration hold) override { hold_ = std::move(hold); }

private:
  void start(double t, const Input& input) override;
  double step(double t, double t_out, const Input& input) override;
  int dimension() const override { return 2 * n_ + 2; }
  int eventCount() const override { return events_.count; }
  void events(double t, const double* x, double* g) override { events_.evaluate(t, x, x + n_, g); }
  void rhs(double t, const double* x, double* xdot) override;
  void jacobian(double t, const double* x, double* jacobian) override;
  /// The rows of q'' in the Jacobian J under the active contacts' forces.
  void contactJacobian(double t, const double* x, Eigen::Ref<Eigen::MatrixXd> J);
  /// x' = [q', q'', Q . q', L] at (t, x) under the inputs u and q_direct; force: n entries for Q.
  void firstOrderRhs(double t, const double* x, const double* u, const double* q_direct, double* force,
                     double* xdot) const;
  /// The error for an entry `value` of x' at (t, x) that is not finite or beyond Simulation::kMaxDerivative:
  /// std::invalid_argument naming the inputs when they made it so, std::domain_error when the state did.
  std::exception_ptr nonFiniteDerivative(double t, const double* x, int entry, double value) const;

  const EventFunctions& events_;
  std::unique_ptr<Integrator> integrator_;
  const Input* input_ = nullptr;            ///< the input of the advance() under way
  ContactAcceleration hold_;                ///< null, or q'' under the active contacts' forces
  Eigen::VectorXd force_;                   ///< Q at the last right-hand-side evaluation
  ForwardDynamicsDerivatives derivatives_;  ///< reused by every Jacobian
};

}  // namespace lagrangian_sim
