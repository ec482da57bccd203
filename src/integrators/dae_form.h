// The DAE form (IDA) of the constrained equations M q'' + h = Q + G^T lambda, f(q) = 0, in the stabilised index-2
// form of Gear, Gupta and Leimkuhler (J. Comput. Appl. Math. 12, 1985): y = [q, v, W, A, lambda, mu] with
//   q' = v + G^T mu,  M v' + h = Q + G^T lambda,  W' = Q . v,  A' = L,  0 = G v,  0 = f(q),
// where mu (zero on the exact solution) keeps the motion on f = 0 and lambda on G q' = 0, so that neither drifts;
// velocity constraints A(q, t) q' + a0 = 0 add their multipliers nu to y and their rows as they are (index 2):
//   M v' + h = Q + G^T lambda + A^T nu,  0 = A v + a0.
#pragma once

#include <memory>
#include <utility>

#include "integration_form.h"
#include "lagrangian_sim/integrators/constrained_dynamics.h"

namespace lagrangian_sim
{
class DaeForm final : public IntegrationForm, private DaeSystem
{
public:
  /// `events` must outlive the form.
  DaeForm(const IntegratorOptions& options, const Model& model, ModelWorkspace& workspace,
          const EventFunctions& events);
  void load(const State& state, double t) override;
  long evaluations() const override { return integrator_->residualEvaluations(); }
  const std::vector<int>& eventsFound() const override { return integrator_->eventsFound(); }
  void setContactAcceleration(ContactAcceleration hold) override { hold_ = std::move(hold); }

private:
  void start(double t, const Input& input) override;
  double step(double t, double t_out, const Input& input) override;
  int dimension() const override { return 2 * n_ + 2 + 2 * m_ + s_; }
  int eventCount() const override { return events_.count; }
  void events(double t, const double* y, const double*, double* g) override { events_.evaluate(t, y, y + n_, g); }
  void differentialEntries(double* id) const override;
  void residual(double t, const double* y, const double* yp, double* r) override;
  void jacobian(double t, const double* y, const double* yp, double cj, double* jac) override;
  /// The active contacts' generalised force at (t, q, v) into contact_force_ (zero when none is active).
  void contactForce(double t, const double* q, const double* v);
  /// The rows of v' in the Jacobian J less the contact force's derivatives (difference quotients: the force comes
  /// from a solve, not from the model's exact derivatives).
  void contactJacobian(double t, const double* y, Eigen::Ref<Eigen::MatrixXd> J);
  /// y' consistent with y (and lambda in y) at time t under `input`: IDA's initial values after a restart.
  void consistentDerivative(double t, const Input& input, Eigen::VectorXd& y, Eigen::VectorXd& yp) const;

  const int m_;  ///< holonomic constraints
  const int s_;  ///< velocity constraints
  const EventFunctions& events_;
  std::unique_ptr<DaeIntegrator> integrator_;
  const Input* input_ = nullptr;  ///< the input of the advance() under way
  Eigen::VectorXd yp_;
  ContactAcceleration hold_;       ///< null, or the one-sided contacts' force (a force beside Q)
  Eigen::VectorXd contact_force_;  ///< the last contactForce(), n
  InverseDynamics inverse_;        ///< reused by every residual and Jacobian
  Eigen::MatrixXd g_;              ///< G, m x n
  Eigen::VectorXd f_;
  Eigen::VectorXd hessians_;
  Eigen::MatrixXd a_, c_dq_;           ///< A and dc/dq of the velocity constraints, s x n
  Eigen::VectorXd c_, a_derivatives_;  ///< A v + a0, and dA/dq (s blocks n x n)
};

}  // namespace lagrangian_sim
