// One way of integrating a model, beside its integrator: the state vector it integrates, the integrator, and how that
// integrator restarts. Every form's vector begins with [q, q', W, A]: the integrated model's coordinates and their
// rates, then the work of the applied forces and the action, integrated as quadratures beside the motion.
//  - OdeForm (CVODE, RK4): x = [q, q', W, A] with x' = [q', q'', Q . q', L];
//  - DaeForm (IDA): the stabilised index-2 form of the constrained equations, [q, v, W, A, lambda, mu, nu];
//  - DiscreteForm (the variational integrator): q and the momentum p = dL/dq', the vector holding the q' of p.
// Simulation is the driver: time, the held input, validation, the minimal state, reconfiguration. A form knows the
// time and the input only as each call passes them. Private to the core library.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/integrators/integrator.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
class IntegrationForm
{
public:
  /// Over `model` and its `workspace` (both must outlive the form), with a state vector of `size` entries.
  IntegrationForm(const Model& model, ModelWorkspace& workspace, int size);
  virtual ~IntegrationForm() = default;
  IntegrationForm(const IntegrationForm&) = delete;
  IntegrationForm& operator=(const IntegrationForm&) = delete;

  /// The held q and q' (the integrated model's coordinates).
  State state() const;
  /// The work of the applied forces and the action integrated since clear(), J and J s.
  double work() const { return x_[2 * n_]; }
  double action() const { return x_[2 * n_ + 1]; }
  /// The held vector: [q, q', W, A] and what the form keeps beside them.
  const Eigen::VectorXd& held() const { return x_; }
  /// The end of the last advance(), not yet held: the same layout.
  const Eigen::VectorXd& pending() const { return pending_; }

  /// Every entry zero (W and A too): a reset.
  void clear() { x_.setZero(); }
  /// W and A as given (another form's, when the events change).
  void setQuadratures(double work, double action)
  {
    x_[2 * n_] = work;
    x_[2 * n_ + 1] = action;
  }
  /// Holds `state` at time t (W and A go on); the next advance() restarts the integrator.
  virtual void load(const State& state, double t);
  /// The next advance() restarts the integrator at the held state: the input changed, or a step was refused.
  void restart() { restart_ = true; }
  /// Integrates from the held state at t to t_out > t under `input`, or to the first zero of the events before it,
  /// into pending(); returns the time reached. On an exception the held state stays, and the next advance()
  /// restarts from it.
  double advance(double t, double t_out, const Input& input);
  /// Per event function, +1 (rising) or -1 (falling) if the last advance() stopped at its zero, else 0.
  virtual const std::vector<int>& eventsFound() const = 0;
  /// pending() becomes the held state.
  virtual void accept() { x_ = pending_; }
  /// What the active one-sided contacts do at (t, q, q'): `hold` writes q'' under their forces (n entries, into qdd
  /// unless null: the ODE form's) and their generalised force (n, into force unless null: the DAE form's, a force
  /// beside the kept constraints' in its residual) and returns true, or returns false when no contact is active. The
  /// discrete form throws std::invalid_argument.
  using ContactAcceleration =
      std::function<bool(double t, const double* q, const double* qd, double* qdd, double* force)>;
  virtual void setContactAcceleration(ContactAcceleration hold);
  /// Right-hand-side, residual or discrete evaluations since the form was made.
  virtual long evaluations() const = 0;

protected:
  /// The integrator starts at the held state at time t under `input`.
  virtual void start(double t, const Input& input) = 0;
  /// The integrator from t to t_out (or to the first event), into pending_; the time reached.
  virtual double step(double t, double t_out, const Input& input) = 0;

  const Model& model_;
  ModelWorkspace& workspace_;
  const int n_;
  Eigen::VectorXd x_;
  Eigen::VectorXd pending_;

private:
  bool restart_ = true;
};

/// The form of the integrator `options` names (validated by the caller), over `model` and its `workspace`, locating
/// the zeros of `events` (which must outlive it; empty: none). Throws std::invalid_argument for events and an
/// integrator that locates none (RK4, the variational integrator).
std::unique_ptr<IntegrationForm> makeIntegrationForm(const IntegratorOptions& options, const Model& model,
                                                     ModelWorkspace& workspace, const EventFunctions& events);

}  // namespace lagrangian_sim
