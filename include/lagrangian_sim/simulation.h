// A running system: a Model, an integrator, the current time and state, the held input, and the accumulated input
// work and action. The Model stays a stateless description of the mechanics; all state lives here, and so does the
// first-order form the integrator works on: x = [q, q', W, A] with x' = [q', q'', Q . q', L], the work W and the
// action A integrated as quadratures beside the motion. No other file knows this layout.
#pragma once

#include <exception>
#include <memory>
#include <string>

#include "lagrangian_sim/integrator.h"
#include "lagrangian_sim/model.h"

namespace lagrangian_sim
{
class Simulation final : private OdeSystem
{
public:
  /// Throws std::invalid_argument on bad options or a bad initial state (the message names the value).
  Simulation(std::shared_ptr<const Model> model, const IntegratorOptions& options, const State& initial);

  const Model& model() const { return *model_; }
  const IntegratorOptions& options() const { return options_; }
  double time() const { return t_; }
  State state() const;
  const Input& input() const { return input_; }
  /// Work done on the system by all applied forces Q since the start or the last reset, J. With no time-dependent
  /// Lagrangian term, E(t) - E(0) equals this (the work-energy balance).
  double inputWork() const { return x_[2 * n_]; }
  /// Integral of L dt since the start or the last reset, J s (Hamilton's action).
  double action() const { return x_[2 * n_ + 1]; }
  /// M, h, Q, q'', T, U, L at the current state and input.
  Dynamics dynamics() const;
  long rhsEvaluations() const { return integrator_->rhsEvaluations(); }

  /// Holds `input` from the current time on (validated: sizes, finiteness, and the current state judged under it by
  /// Model::stateViolation; std::invalid_argument otherwise, with the held input unchanged). A changed input restarts
  /// the integrator at this boundary; an unchanged one costs nothing.
  void setInput(const Input& input);
  /// Integrates to t >= time() with the input held. Throws IntegrationError if the solver fails or the state leaves
  /// the coordinates' domain; the state and time then stay at the last good values and the next call restarts the
  /// integrator from them.
  void advanceTo(double t);
  /// Replaces q and q' (validated, under the inputs held); time, work and action go on.
  void setState(const State& state);
  /// Back to `state` at t = 0, with work and action zero and the input cleared.
  void reset(const State& state);

  /// The largest |x'| entry the integrators are given. CVODE's error control takes weighted RMS norms, which square
  /// f_i / (rel_tol |x_i| + abs_tol) with abs_tol down to 1e-20: at |f_i| = 1e100 that is 1e240, short of overflow
  /// (1.8e308), while a 1e308 N push on a finite state would wreck the solver's step size without one non-finite
  /// value. No system of the notes comes near (1e100 m/s^2).
  static constexpr double kMaxDerivative = 1e100;

private:
  int dimension() const override { return 2 * n_ + 2; }
  void rhs(double t, const double* x, double* xdot) override;
  /// x' = [q', q'', Q . q', L] at (t, x) under the inputs u and q_direct; force: dof() entries of scratch for Q.
  void firstOrderRhs(double t, const double* x, const double* u, const double* q_direct, double* force,
                     double* xdot) const;
  void jacobian(double t, const double* x, double* jac) override;
  void load(const State& state);
  /// The error for an entry `value` of x' at (t, x) that is not finite or beyond kMaxDerivative:
  /// std::invalid_argument naming the inputs when they made it so, std::domain_error when the state did.
  std::exception_ptr nonFiniteDerivative(double t, const double* x, int entry, double value) const;
  /// " F = 1e+308 N Q_x = 2": the non-zero entries of an input, named, for messages.
  std::string describeInputs(const Input& input) const;

  std::shared_ptr<const Model> model_;
  IntegratorOptions options_;
  int n_;
  std::unique_ptr<Integrator> integrator_;
  double t_ = 0.0;
  Eigen::VectorXd x_;
  Eigen::VectorXd scratch_;
  Eigen::VectorXd force_;                   ///< Q at the last right-hand-side evaluation
  ForwardDynamicsDerivatives derivatives_;  ///< reused by every Jacobian
  Input input_;
  bool restart_ = true;
};

}  // namespace lagrangian_sim
