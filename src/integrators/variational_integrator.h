// A variational integrator (Marsden and West, "Discrete mechanics and variational integrators", Acta Numerica 10,
// 2001): Hamilton's principle discretised instead of the Euler-Lagrange equations. The discrete Lagrangian is the
// Galerkin one of M&W section 2.6.6: q(t) a polynomial of degree s on each step, the action integral of L taken by
// s-point Gauss-Legendre quadrature,
//   L_d(q_k, q_k+1) = h sum_i b_i L(Q_i, V_i, t_k + c_i h),   Q_i = q_k + h sum_j a_ij V_j,
// with the discrete Lagrange-d'Alembert forces taken by the same quadrature. Its discrete Euler-Lagrange equations in
// position-momentum form are the symplectic partitioned Runge-Kutta method of Gauss's coefficients (M&W theorem
// 2.6.1): for the stage velocities V_i,
//   dL/dq'(Q_i, V_i) = p_k + h sum_j a_ij (dL/dq + Q)(Q_j, V_j),          solved by Newton's method,
//   q_k+1 = q_k + h sum_i b_i V_i,   p_k+1 = p_k + h sum_i b_i (dL/dq + Q)(Q_i, V_i),   explicit.
// Order 2s. With s = 1 this is the midpoint rule, L_d = h L((q_k + q_k+1) / 2, (q_k+1 - q_k) / h). The map
// (q_k, p_k) -> (q_k+1, p_k+1) is symplectic, keeps the momentum of a cyclic coordinate exactly (its dL/dq is zero
// to the bit), and its energy error stays bounded. The Newton Jacobian is exact (Model::momentumTerms: the momenta's
// derivatives in (q, q'), differentiated symbolically and compiled); it is kept from iteration to iteration and from
// step to step while the iteration contracts by a factor 0.003 or better, and for at most 100 steps (simplified Newton,
// as RADAU5 keeps its Jacobian: Hairer and Wanner, "Solving ODEs II", IV.8). Newton starts from a predictor: the stage
// velocities of the last two steps extrapolated to this step's nodes, plus the error that extrapolation made in the
// last four steps, itself extrapolated (it varies smoothly from step to step; on the cart pendulum at order 4 and 2 ms
// it takes the first correction from 3e-7 to 1e-14 relative). A step is accepted when the Newton correction of the
// iterate its terms were evaluated at is below 1e-13 relative to the stage velocities: that correction is the iterate's
// error with a good Jacobian, so most steps take one evaluation per stage and no Jacobian.
//
// A model that keeps holonomic constraints f(q) = 0 (the constrained formulation) takes the constrained discrete
// Euler-Lagrange equations of the midpoint L_d instead (M&W section 3.5; RATTLE, Andersen 1983, in its variational
// form): with G = df/dq and the multipliers' impulses split between the ends of the step,
//   p_k = dL/dq' - (h / 2)(dL/dq + Q) - (h / 2) G(q_k)^T lambda,   f(q_k+1) = 0,      Newton on (q_k+1, lambda),
//   p_k+1 = p_k + h (dL/dq + Q) + (h / 2) G(q_k)^T lambda + (h / 2) G(q_k+1)^T mu,   G(q_k+1) q'_k+1 = 0,
// the second solved for mu with q'_k+1 the velocity of p_k+1. Both constraints hold to Newton's tolerance at every
// step. The scheme is symmetric and symplectic on the constraint manifold: order 2, and order 4 by Yoshida's triple
// jump of it (Phys. Lett. A 150, 1990).
// Private to the core library; Simulation uses it.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/integrators/integrator.h"
#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
/// The s-stage Gauss-Legendre coefficients on [0, 1]: nodes c (ascending), weights b, and a_ij = the integral from 0
/// to c_i of the j-th Lagrange polynomial on the nodes (the collocation method of order 2s).
struct GaussLegendre
{
  Eigen::VectorXd c, b;
  Eigen::MatrixXd a;
};
GaussLegendre gaussLegendre(int stages);

class VariationalIntegrator
{
public:
  /// options: validated (variational_order 2, 4, 6 or 8: s = order / 2 stages; variational_step > 0). With
  /// constraints, orders 2 and 4 only (std::invalid_argument otherwise).
  VariationalIntegrator(const IntegratorOptions& options, const Model& model);

  /// Advances (q, p) from t to t_out >= t in equal steps of at most variational_step, under `input` held,
  /// accumulating the work of Q and the discrete action sum_k L_d (both by the quadrature of L_d). `velocity` (q' at
  /// t) seeds Newton's method when there is no previous step to extrapolate. Throws IntegrationError, naming the
  /// time, when Newton's method does not converge; q, p, work and action are then unchanged.
  void advance(double t, double t_out, const Input& input, const Eigen::VectorXd& velocity, Eigen::VectorXd& q,
               Eigen::VectorXd& p, double& work, double& action);
  /// Forget the previous step (after the state was set): the next step starts Newton's method from `velocity`.
  void restart()
  {
    have_history_ = have_older_ = false;
    bias_count_ = 0;
    jacobian_current_ = false;
  }
  /// p = dL/dq' at (q, q', t): the discrete state of a continuous one.
  Eigen::VectorXd momentum(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) const;
  /// The q' with dL/dq'(q, q', t) = p (velocityOfMomentum, without allocation), from the guess in v: the velocity
  /// the node publishes.
  void velocity(const Eigen::VectorXd& q, const Eigen::VectorXd& p, double t, Eigen::Ref<Eigen::VectorXd> v);
  /// Evaluations of the stage terms since construction (each one stage's L gradient and Q; with Jacobian or not).
  long evaluations() const { return evaluations_; }
  /// Of those, the evaluations with the Jacobian (one per stage at every Newton Jacobian).
  long jacobianEvaluations() const { return jacobian_evaluations_; }

  static constexpr int kMaxIterations = 50;
  /// A Newton Jacobian is kept for the next step when no iteration of this one contracted by less than this.
  static constexpr double kReuseContraction = 0.003;
  /// Steps a kept Jacobian serves at most.
  static constexpr int kMaxJacobianAge = 100;
  /// How many steps' extrapolation errors are extrapolated in turn (polynomially, degree kBiasHistory - 1).
  static constexpr int kBiasHistory = 4;
  /// Newton's method stops when the correction of the stage velocities is below this, relative to 1 + |V|.
  static constexpr double kTolerance = 1e-13;

private:
  /// One step of size h from (t, q, p).
  void step(double t, double h, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p, double& work,
            double& action);
  /// One constrained (RATTLE) step of size h (negative inside the fourth-order composition) from (t, q, p).
  void constrainedStep(double t, double h, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p, double& work,
                       double& action);
  /// Newton's starting point for a step of size h: the stage velocities of the last steps extrapolated, corrected
  /// by the extrapolation's own error in the last steps (seed_velocity_ when there is no last step).
  void predict(double h);
  /// Every stage's terms at the stage velocities V_ (with their Jacobians, or not).
  void evaluateStages(double t, double h, const Input& input, const Eigen::VectorXd& q, bool with_derivatives);
  /// Whether Newton's method has converged after a relative correction `change` (the previous one before it).
  static bool converged(int iteration, double change, double previous_change);
  [[noreturn]] void notConverged(double t, double h, double change) const;

  IntegratorOptions options_;
  const Model& model_;
  std::unique_ptr<ModelWorkspace> workspace_;  ///< model_'s, for every evaluation of a step
  int n_, s_, m_;
  GaussLegendre tableau_;
  long evaluations_ = 0, jacobian_evaluations_ = 0;
  std::vector<MomentumTerms> stages_;
  Eigen::VectorXd stage_velocities_;  ///< V_1, ..., V_s, stacked (s n)
  Eigen::VectorXd stage_position_, residual_, correction_;
  Eigen::MatrixXd jacobian_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::MatrixXd jacobian_inverse_;
  bool have_history_ = false;
  bool jacobian_current_ = false;  ///< lu_ holds a stage Jacobian for steps of jacobian_step_ (reused across steps)
  double jacobian_step_ = 0.0;
  int jacobian_age_ = 0;  ///< steps since the Jacobian was computed
  Eigen::VectorXd seed_velocity_;
  Eigen::VectorXd previous_stage_velocities_;  ///< the last step's V_i: extrapolated to seed the next one
  double previous_step_ = 0.0;
  bool have_older_ = false;  ///< the step before the previous one is known too
  Eigen::VectorXd older_stage_velocities_;
  double older_step_ = 0.0;
  std::vector<double> seed_times_;  ///< the times of the known stage velocities, relative to the step's start
  Eigen::MatrixXd weights_;         ///< the extrapolation's weights (s x 2s), for the steps below
  int weights_known_ = 0;
  double weights_h_ = 0.0, weights_previous_ = 0.0, weights_older_ = 0.0;
  Eigen::VectorXd predicted_velocities_;  ///< this step's extrapolated V_i, before the bias
  /// The extrapolation's error (converged V_i less extrapolated) in the last steps, newest first: s n x
  /// kBiasHistory, bias_count_ of them known (steps of one size, under one input).
  Eigen::MatrixXd biases_, saved_biases_;
  int bias_count_ = 0;
  Eigen::VectorXd q_new_, p_new_, saved_velocities_, saved_older_;  ///< advance's
  Input last_input_;  ///< the input of the last advance: a change of it makes the biases no guide
  Eigen::VectorXd zero_input_, velocity_step_;  ///< velocity()'s
  MomentumTerms velocity_terms_;
  Eigen::LDLT<Eigen::MatrixXd> velocity_mass_;  ///< sized by its first compute (LDLT(size) leaves its state undefined)
  // The constrained step's: G(q_k), f and G at q_k+1, and the multipliers of the last step (the next one's seed).
  Eigen::MatrixXd g_start_, g_end_;
  Eigen::VectorXd f_end_, multipliers_, end_multipliers_;
  Eigen::MatrixXd kkt_;
  Eigen::VectorXd kkt_residual_, kkt_correction_, end_position_, end_velocity_;
  MomentumTerms end_terms_;
};

}  // namespace lagrangian_sim
