// Classic fixed-step fourth-order Runge-Kutta: a baseline to compare CVODE against (no error control). Private to
// the core library like every integrator: users get it through makeIntegrator.
#pragma once

#include <string>

#include "lagrangian_sim/integrators/integrator.h"

namespace lagrangian_sim
{
class Rk4Integrator final : public Integrator
{
public:
  /// step: the largest step, s (> 0 and finite, as makeIntegrator has checked). Each advance() takes equal steps no
  /// larger than it, landing on t_out exactly.
  Rk4Integrator(double step, OdeSystem& system);

  void initialize(double t0, const Eigen::VectorXd& x0) override;
  double advance(double t_out, Eigen::VectorXd& x) override;
  std::string name() const override { return "rk4"; }
  long rhsEvaluations() const override { return evaluations_; }

private:
  void evaluate(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot);

  double step_;
  OdeSystem& system_;
  double t_ = 0.0;
  Eigen::VectorXd x_, k1_, k2_, k3_, k4_, tmp_;
  long evaluations_ = 0;
};

}  // namespace lagrangian_sim
