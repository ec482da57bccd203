// A variational integrator (Marsden and West, "Discrete mechanics and variational integrators", Acta Numerica 10,
// 2001): Hamilton's principle discretised instead of the Euler-Lagrange equations. The discrete Lagrangian of the
// midpoint rule,
//   L_d(q_k, q_k+1) = h L((q_k + q_k+1) / 2, (q_k+1 - q_k) / h, t_k + h / 2),
// with the midpoint discrete forces F_d^-(q_k, q_k+1) = F_d^+(q_k, q_k+1) = (h / 2) Q(midpoint) (the discrete
// Lagrange-d'Alembert principle), gives the position-momentum form of the discrete Euler-Lagrange equations
//   p_k   = -D1 L_d - F_d^- = dL/dq' - (h / 2) (dL/dq + Q),   solved for q_k+1 by Newton's method,
//   p_k+1 =  D2 L_d + F_d^+ = dL/dq' + (h / 2) (dL/dq + Q) = p_k + h (dL/dq + Q),   explicit,
// all at the midpoint (Model::discreteStepTerms: one evaluation in nested first-order duals per Newton iteration).
// The map (q_k, p_k) -> (q_k+1, p_k+1) is symplectic and keeps the momentum of a cyclic coordinate exactly; its
// energy error stays bounded. Order 2; order 4 by Yoshida's symmetric triple jump (Phys. Lett. A 150, 1990) of three
// midpoint steps of h / (2 - 2^(1/3)), -2^(1/3) h / (2 - 2^(1/3)) and h / (2 - 2^(1/3)). The Jacobian of the Newton
// step is exact (dual numbers along q_k+1). Private to the core library; Simulation uses it.
#pragma once

#include <Eigen/Dense>

#include "lagrangian_sim/integrator.h"
#include "lagrangian_sim/model.h"

namespace lagrangian_sim
{
class VariationalIntegrator
{
public:
  /// options: validated (variational_order 2 or 4, variational_step > 0).
  VariationalIntegrator(const IntegratorOptions& options, const Model& model);

  /// Advances (q, p) from t to t_out >= t in equal steps of at most variational_step, under `input` held,
  /// accumulating the work of Q (midpoint rule) and the discrete action sum_k L_d. Throws IntegrationError, naming
  /// the time, when Newton's method does not converge; q, p, work and action are then unchanged.
  void advance(double t, double t_out, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p, double& work,
               double& action);
  /// p = dL/dq' at (q, q', t): the discrete state of a continuous one.
  Eigen::VectorXd momentum(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) const;
  /// The q' with dL/dq'(q, q', t) = p (Newton on the momenta, from `guess`): the velocity the node publishes.
  Eigen::VectorXd velocity(const Eigen::VectorXd& q, const Eigen::VectorXd& p, double t,
                           const Eigen::VectorXd& guess) const;
  /// Newton iterations since construction (each evaluates L's partials and Q's derivatives once).
  long evaluations() const { return evaluations_; }

  static constexpr int kMaxIterations = 50;

private:
  /// One midpoint step of size h (negative inside the fourth-order composition) from (t, q, p).
  void midpointStep(double t, double h, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p, double& work,
                    double& action);

  IntegratorOptions options_;
  const Model& model_;
  int n_;
  long evaluations_ = 0;
  DiscreteStepTerms terms_;  ///< reused by every Newton iteration
  Eigen::VectorXd residual_;
  Eigen::VectorXd last_velocity_;  ///< (q_k+1 - q_k) / h of the last step: the next step's initial guess
};

}  // namespace lagrangian_sim
