#include "variational_integrator.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lagrangian_sim
{
GaussLegendre gaussLegendre(int stages)
{
  // Golub and Welsch (Math. Comp. 23, 1969): the nodes are the eigenvalues of the Jacobi matrix of the Legendre
  // polynomials, the weights the squared first components of its normalised eigenvectors; mapped from [-1, 1].
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(stages, stages);
  for (int k = 1; k < stages; ++k)
    jacobi(k, k - 1) = jacobi(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobi);
  GaussLegendre g;
  g.c = (eigen.eigenvalues().array() + 1.0) / 2.0;
  g.b = eigen.eigenvectors().row(0).transpose().array().square();
  // a_ij: sum_j a_ij c_j^m = c_i^(m+1) / (m + 1) for m < s (the stage quadratures exact for degree s - 1).
  Eigen::MatrixXd powers(stages, stages), integrals(stages, stages);
  for (int m = 0; m < stages; ++m)
    for (int i = 0; i < stages; ++i)
    {
      powers(m, i) = std::pow(g.c[i], m);
      integrals(m, i) = std::pow(g.c[i], m + 1) / (m + 1);
    }
  g.a = powers.fullPivLu().solve(integrals).transpose();
  return g;
}

VariationalIntegrator::VariationalIntegrator(const IntegratorOptions& options, const Model& model)
    : options_(options),
      model_(model),
      workspace_(model.makeWorkspace()),
      n_(model.coordinateCount()),
      // The constrained step is the midpoint one (one stage), composed for order 4.
      s_(model.constraintCount() > 0 ? 1 : static_cast<int>(options.variational_order / 2)),
      m_(model.constraintCount())
{
  if (m_ > 0 && options.variational_order > 4)
    throw std::invalid_argument("parameter 'variational_order' must be 2 or 4 for " + model.description().name +
                                "'s constrained formulation (RATTLE and its triple jump), got " +
                                std::to_string(options.variational_order));
  g_start_ = g_end_ = Eigen::MatrixXd::Zero(m_, n_);
  kkt_ = Eigen::MatrixXd::Zero(n_ + m_, n_ + m_);
  kkt_residual_ = kkt_correction_ = Eigen::VectorXd::Zero(n_ + m_);
  end_position_ = end_velocity_ = Eigen::VectorXd::Zero(n_);
  f_end_ = multipliers_ = end_multipliers_ = Eigen::VectorXd::Zero(m_);
  tableau_ = gaussLegendre(s_);
  stages_.resize(s_);
  stage_velocities_ = Eigen::VectorXd::Zero(s_ * n_);
  previous_stage_velocities_ = older_stage_velocities_ = predicted_velocities_ = stage_velocities_;
  biases_ = Eigen::MatrixXd::Zero(s_ * n_, kBiasHistory);
  seed_times_.assign(2 * s_, 0.0);
  weights_ = Eigen::MatrixXd::Zero(s_, 2 * s_);
  stage_position_ = Eigen::VectorXd::Zero(n_);
  residual_ = correction_ = stage_velocities_;
  jacobian_ = Eigen::MatrixXd::Zero(s_ * n_, s_ * n_);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(s_ * n_);
  seed_velocity_ = velocity_step_ = Eigen::VectorXd::Zero(n_);
  zero_input_ = Eigen::VectorXd::Zero(model.inputCount());  // p does not depend on the inputs
}

Eigen::VectorXd VariationalIntegrator::momentum(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) const
{
  return model_.lagrangianPartials(q, qd, t).dL_dqd;
}

void VariationalIntegrator::velocity(const Eigen::VectorXd& q, const Eigen::VectorXd& p, double t,
                                     Eigen::Ref<Eigen::VectorXd> v)
{
  // velocityOfMomentum's simplified Newton on d2L/dq'2 (exact in one step for L = T - U), on members: the node asks
  // for it at every output.
  model_.momentumTerms(*workspace_, q.data(), v.data(), t, zero_input_.data(), nullptr, true, velocity_terms_);
  velocity_mass_.compute(velocity_terms_.momentum_jacobian.rightCols(n_));
  for (int i = 0; i < kMaxIterations; ++i)
  {
    velocity_step_ = velocity_terms_.momentum - p;
    velocity_mass_.solveInPlace(velocity_step_);
    v -= velocity_step_;
    if (!(velocity_step_.lpNorm<Eigen::Infinity>() > 1e-15 * (1.0 + v.lpNorm<Eigen::Infinity>())))
      return;
    model_.momentumTerms(*workspace_, q.data(), v.data(), t, zero_input_.data(), nullptr, false, velocity_terms_);
  }
}

void VariationalIntegrator::evaluateStages(double t, double h, const Input& input, const Eigen::VectorXd& q,
                                           bool with_derivatives)
{
  // Plain loops: n and s are a handful, where Eigen's dynamic-size expressions cost more than the arithmetic.
  const double* v = stage_velocities_.data();
  double* x = stage_position_.data();
  for (int i = 0; i < s_; ++i)
  {
    for (int k = 0; k < n_; ++k)
      x[k] = q[k];
    for (int j = 0; j < s_; ++j)
    {
      const double w = h * tableau_.a(i, j);
      for (int k = 0; k < n_; ++k)
        x[k] += w * v[j * n_ + k];
    }
    model_.momentumTerms(*workspace_, x, v + i * n_, t + tableau_.c[i] * h, input.applied.data(),
                         input.generalized.data(), with_derivatives, stages_[i]);
  }
  evaluations_ += s_;
  if (with_derivatives)
    jacobian_evaluations_ += s_;
}

void VariationalIntegrator::predict(double h)
{
  const int sn = s_ * n_;
  double* v = stage_velocities_.data();
  if (!have_history_)
  {
    for (int i = 0; i < s_; ++i)
      for (int k = 0; k < n_; ++k)
        v[i * n_ + k] = seed_velocity_[k];
    return;
  }
  // The stage velocities of the last two steps (the previous one's alone after a restart), interpolated in time and
  // extrapolated to this step's nodes by Lagrange's polynomial; its weights change only with the steps.
  const int known = have_older_ ? 2 * s_ : s_;
  if (known != weights_known_ || h != weights_h_ || previous_step_ != weights_previous_ ||
      older_step_ != weights_older_)
  {
    const auto& c = tableau_.c;
    for (int j = 0; j < s_; ++j)
    {
      seed_times_[j] = (c[j] - 1.0) * previous_step_;
      seed_times_[s_ + j] = -previous_step_ + (c[j] - 1.0) * older_step_;
    }
    for (int i = 0; i < s_; ++i)
      for (int j = 0; j < known; ++j)
      {
        double lagrange = 1.0;
        for (int m = 0; m < known; ++m)
          if (m != j)
            lagrange *= (c[i] * h - seed_times_[m]) / (seed_times_[j] - seed_times_[m]);
        weights_(i, j) = lagrange;
      }
    weights_known_ = known;
    weights_h_ = h;
    weights_previous_ = previous_step_;
    weights_older_ = older_step_;
  }
  const double* previous = previous_stage_velocities_.data();
  const double* older = older_stage_velocities_.data();
  for (int i = 0; i < s_; ++i)
    for (int k = 0; k < n_; ++k)
    {
      double sum = 0.0;
      for (int j = 0; j < known; ++j)
        sum += weights_(i, j) * (j < s_ ? previous[j * n_ + k] : older[(j - s_) * n_ + k]);
      v[i * n_ + k] = sum;
    }
  // The extrapolation's own error varies slowly from step to step (the stage values carry an O(h^(s+1)) error of
  // their own, not smooth across the stages of one step): that of the last two steps, extrapolated, is added. From
  // 3e-7 to 2e-11 relative on the cart pendulum at order 4 and 2 ms, one or two Newton iterations fewer.
  for (int k = 0; k < sn; ++k)
    predicted_velocities_[k] = v[k];
  // Polynomial extrapolation in the step index: the binomial coefficients of the count's backward differences.
  static constexpr double kCoefficients[kBiasHistory][kBiasHistory] = {
      {1, 0, 0, 0}, {2, -1, 0, 0}, {3, -3, 1, 0}, {4, -6, 4, -1}};
  if (bias_count_ > 0 && std::abs(h - previous_step_) <= 1e-9 * h)
    for (int m = 0; m < bias_count_; ++m)
    {
      const double w = kCoefficients[bias_count_ - 1][m];
      const double* b = biases_.data() + m * sn;
      for (int k = 0; k < sn; ++k)
        v[k] += w * b[k];
    }
}

void VariationalIntegrator::step(double t, double h, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p,
                                 double& work, double& action)
{
  const auto& a = tableau_.a;
  const int sn = s_ * n_;
  const bool same_step = std::abs(h - previous_step_) <= 1e-9 * h;
  predict(h);
  const double scale = 1.0 + stage_velocities_.lpNorm<Eigen::Infinity>();
  // A kept Jacobian is refreshed after kMaxJacobianAge steps even when every step converged at once: the first
  // correction is the error estimate that accepts a step, and it is only as good as the Jacobian.
  bool converged = false,
       refresh = !jacobian_current_ || std::abs(h - jacobian_step_) > 0.01 * h || ++jacobian_age_ > kMaxJacobianAge;
  double change = 0.0, previous_change = std::numeric_limits<double>::infinity(), slowest = 0.0;
  for (int it = 0; it < kMaxIterations && !converged; ++it)
  {
    evaluateStages(t, h, input, q, refresh);
    if (refresh)
    {
      // d/dV_j of dL/dq'(Q_i, V_i) - h sum_l a_il f(Q_l, V_l), f = dL/dq + Q, with dQ_i/dV_j = h a_ij.
      for (int i = 0; i < s_; ++i)
        for (int j = 0; j < s_; ++j)
        {
          auto block = jacobian_.block(i * n_, j * n_, n_, n_);
          block = (h * a(i, j)) * stages_[i].momentum_jacobian.leftCols(n_) -
                  (h * a(i, j)) * stages_[j].force_jacobian.rightCols(n_);
          if (i == j)
            block += stages_[i].momentum_jacobian.rightCols(n_);
          for (int l = 0; l < s_; ++l)
            block -= (h * h * a(i, l) * a(l, j)) * stages_[l].force_jacobian.leftCols(n_);
        }
      lu_.compute(jacobian_);
      // Applied as an explicit inverse: a product of size s n is cheaper than two triangular solves of dynamic size,
      // and simplified Newton needs no backward-stable solve (the residual is what converges).
      jacobian_inverse_ = lu_.inverse();
      refresh = false;
      jacobian_current_ = true;
      jacobian_step_ = h;
      jacobian_age_ = 0;
    }
    double* r = residual_.data();
    for (int i = 0; i < s_; ++i)
      for (int k = 0; k < n_; ++k)
      {
        double sum = stages_[i].momentum[k] - p[k];
        for (int j = 0; j < s_; ++j)
          sum -= h * a(i, j) * stages_[j].force[k];
        r[i * n_ + k] = sum;
      }
    double largest = 0.0;
    bool finite = true;
    for (int k = 0; k < sn; ++k)
    {
      double sum = 0.0;
      for (int l = 0; l < sn; ++l)
        sum += jacobian_inverse_(k, l) * r[l];
      correction_[k] = sum;
      largest = std::max(largest, std::abs(sum));
      finite = finite && std::isfinite(sum);
    }
    if (!finite)
      break;
    // The correction of the stage velocities, relative to them: with an exact or a slowly aging Jacobian, the error
    // of the iterate the terms were just evaluated at. Below the tolerance the step is taken with that iterate and
    // those terms (no evaluation after the last correction); the remaining error is near rounding.
    change = largest / scale;
    const double theta = it > 0 ? change / previous_change : 0.0;
    if (change <= kTolerance || (change <= 10 * kTolerance && theta >= 0.5))  // converged, or stalled at rounding
    {
      converged = true;
      break;
    }
    for (int k = 0; k < sn; ++k)
      stage_velocities_[k] -= correction_[k];
    if (it > 0)
      slowest = std::max(slowest, theta);
    // A simplified-Newton Jacobian that no longer contracts fast is refreshed.
    refresh = it > 0 && theta > 0.1;
    previous_change = change;
  }
  if (!converged || !stage_velocities_.allFinite())
    notConverged(t, h, change);
  // Kept for the next step while it contracted fast; refreshed at its first slow iteration otherwise.
  jacobian_current_ = slowest <= kReuseContraction;
  // The history keeps the iterate improved by its last correction (the step itself is taken with the iterate its
  // terms were evaluated at).
  bias_count_ = !have_history_ ? 0 : same_step ? std::min(bias_count_ + 1, kBiasHistory) : 1;
  for (int m = kBiasHistory - 1; m > 0; --m)
    biases_.col(m) = biases_.col(m - 1);
  for (int k = 0; k < sn; ++k)
    biases_(k, 0) = stage_velocities_[k] - correction_[k] - predicted_velocities_[k];
  // q_k+1 = q_k + h sum b_i V_i and p_k+1 = p_k + h sum b_i (dL/dq + Q)_i. Written so, a cyclic coordinate's
  // momentum does not change by a single bit, and the momenta do not pick up the rounding of dL/dq' at q_k+1
  // (amplified by 1 / h through the velocities).
  for (int i = 0; i < s_; ++i)
  {
    const double w = h * tableau_.b[i];
    const double* v = stage_velocities_.data() + i * n_;
    for (int k = 0; k < n_; ++k)
    {
      q[k] += w * v[k];
      p[k] += w * stages_[i].force[k];
      work += w * stages_[i].generalized_force[k] * v[k];
    }
    action += w * stages_[i].lagrangian;
  }
  older_stage_velocities_.swap(previous_stage_velocities_);
  previous_stage_velocities_ = stage_velocities_ - correction_;
  older_step_ = previous_step_;
  previous_step_ = h;
  have_older_ = have_history_;
  have_history_ = true;
}

bool VariationalIntegrator::converged(int iteration, double change, double previous_change)
{
  if (change <= 1e-15)
    return true;
  if (iteration == 0)
    return false;
  // Newton's corrections contract by theta per iteration, so what is left after this one is about
  // theta / (1 - theta) times it (Hairer and Wanner, "Solving ODEs II", IV.8); or the iteration stalled at rounding.
  const double theta = change / previous_change;
  return (theta < 0.5 && theta / (1.0 - theta) * change <= 1e-15) || (change <= 1e-14 && theta >= 0.5);
}

void VariationalIntegrator::notConverged(double t, double h, double change) const
{
  std::ostringstream msg;
  msg << model_.description().name << ": the variational integrator's Newton iteration did not converge in "
      << kMaxIterations << " iterations at t = " << t << " s (step " << h << " s, last relative correction " << change
      << ")";
  throw IntegrationError(msg.str());
}

void VariationalIntegrator::constrainedStep(double t, double h, const Input& input, Eigen::VectorXd& q,
                                            Eigen::VectorXd& p, double& work, double& action)
{
  // Unknowns: V = (q_k+1 - q_k) / h and lambda, seeded with the last step's.
  Eigen::VectorXd& v = stage_velocities_;
  if (have_history_)
  {
    v = previous_stage_velocities_;
    multipliers_ = end_multipliers_;
  }
  else
  {
    v = seed_velocity_;
    multipliers_.setZero();
  }
  model_.constraints(*workspace_, q.data(), nullptr, nullptr, g_start_.data(), nullptr);
  // Both Newton iterations solve a saddle-point system [[J, -(h/2) G^T], [G, 0]] of size n + m (members: no
  // allocation per step).
  Eigen::MatrixXd& jacobian = kkt_;
  Eigen::VectorXd &residual = kkt_residual_, &correction = kkt_correction_;
  const double tm = t + h / 2;
  const double scale = 1.0 + q.lpNorm<Eigen::Infinity>();
  MomentumTerms& mid = stages_[0];
  bool done = false;
  double change = 0.0, previous_change = 0.0;
  // The first block row: dL/dq' - (h / 2)(dL/dq + Q) - (h / 2) G(q_k)^T lambda - p_k at the midpoint
  // q_k + (h / 2) V; the second: f(q_k + h V) / h, whose derivative along V is G(q_k+1). Full Newton: the
  // constraint's Jacobian changes with V.
  for (int it = 0; it < kMaxIterations && !done; ++it)
  {
    stage_position_ = q + (h / 2) * v;
    model_.momentumTerms(*workspace_, stage_position_.data(), v.data(), tm, input.applied.data(),
                         input.generalized.data(), true, mid);
    evaluations_ += 1;
    jacobian_evaluations_ += 1;
    end_position_ = q + h * v;
    model_.constraints(*workspace_, end_position_.data(), nullptr, f_end_.data(), g_end_.data(), nullptr);
    residual.head(n_) = mid.momentum - (h / 2) * mid.force - (h / 2) * (g_start_.transpose() * multipliers_) - p;
    residual.tail(m_) = f_end_ / h;
    jacobian.topLeftCorner(n_, n_) =
        (h / 2) * mid.momentum_jacobian.leftCols(n_) + mid.momentum_jacobian.rightCols(n_) -
        (h * h / 4) * mid.force_jacobian.leftCols(n_) - (h / 2) * mid.force_jacobian.rightCols(n_);
    jacobian.topRightCorner(n_, m_) = -(h / 2) * g_start_.transpose();
    jacobian.bottomLeftCorner(m_, n_) = g_end_;
    jacobian.bottomRightCorner(m_, m_).setZero();
    correction = jacobian.partialPivLu().solve(residual);
    if (!correction.allFinite())
      break;
    v -= correction.head(n_);
    multipliers_ -= correction.tail(m_);
    change = std::abs(h) * correction.head(n_).lpNorm<Eigen::Infinity>() / scale;
    done = converged(it, change, previous_change);
    previous_change = change;
  }
  if (!done || !v.allFinite() || !multipliers_.allFinite())
    notConverged(t, h, change);
  stage_position_ = q + (h / 2) * v;
  model_.momentumTerms(*workspace_, stage_position_.data(), v.data(), tm, input.applied.data(),
                       input.generalized.data(), false, mid);
  evaluations_ += 1;
  end_position_ = q + h * v;
  const Eigen::VectorXd& q1 = end_position_;
  // p_k+1 before the end impulse; then mu, with G(q_k+1) q'_k+1 = 0 for the velocity of p_k+1: Newton on
  // dL/dq'(q_k+1, q') - p - (h / 2) G(q_k+1)^T mu = 0, G(q_k+1) q' = 0 (linear in q' for L = T - U: one iteration).
  p = p + h * mid.force + (h / 2) * (g_start_.transpose() * multipliers_);  // before the end impulse
  model_.constraints(*workspace_, q1.data(), nullptr, nullptr, g_end_.data(), nullptr);
  Eigen::VectorXd& end_velocity = end_velocity_;
  end_velocity = v;
  end_multipliers_ = multipliers_;
  done = false;
  previous_change = 0.0;
  for (int it = 0; it < kMaxIterations && !done; ++it)
  {
    model_.momentumTerms(*workspace_, q1.data(), end_velocity.data(), t + h, input.applied.data(),
                         input.generalized.data(), true, end_terms_);
    evaluations_ += 1;
    jacobian_evaluations_ += 1;
    residual.head(n_) = end_terms_.momentum - p - (h / 2) * (g_end_.transpose() * end_multipliers_);
    residual.tail(m_) = g_end_ * end_velocity;
    jacobian.topLeftCorner(n_, n_) = end_terms_.momentum_jacobian.rightCols(n_);
    jacobian.topRightCorner(n_, m_) = -(h / 2) * g_end_.transpose();
    jacobian.bottomLeftCorner(m_, n_) = g_end_;
    jacobian.bottomRightCorner(m_, m_).setZero();
    correction = jacobian.partialPivLu().solve(residual);
    if (!correction.allFinite())
      break;
    end_velocity -= correction.head(n_);
    end_multipliers_ -= correction.tail(m_);
    change = std::abs(h) * correction.head(n_).lpNorm<Eigen::Infinity>() / scale;
    done = converged(it, change, previous_change);
    previous_change = change;
  }
  if (!done || !end_velocity.allFinite())
    notConverged(t, h, change);
  p = p + (h / 2) * (g_end_.transpose() * end_multipliers_);
  work += h * mid.generalized_force.dot(v);
  action += h * mid.lagrangian;
  q = q1;
  previous_stage_velocities_ = end_velocity;
  previous_step_ = h;
  have_history_ = true;
}

void VariationalIntegrator::advance(double t, double t_out, const Input& input, const Eigen::VectorXd& velocity,
                                    Eigen::VectorXd& q, Eigen::VectorXd& p, double& work, double& action)
{
  if (!(t_out >= t))
    throw IntegrationError("variational: cannot advance backwards in time");
  if (t_out == t)
    return;
  const long steps = std::max(1L, static_cast<long>(std::ceil((t_out - t) / options_.variational_step - 1e-9)));
  const double h = (t_out - t) / static_cast<double>(steps);
  // Stepped on copies (members: no allocation per call), so that a failed step leaves the state as it was.
  q_new_ = q;
  p_new_ = p;
  Eigen::VectorXd &q_new = q_new_, &p_new = p_new_;
  double work_new = work, action_new = action;
  // A step in the input bends the path: the bias the last step's extrapolation had is no guide after it.
  const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return a.size() == b.size() && a == b; };
  if (!same(input.applied, last_input_.applied) || !same(input.generalized, last_input_.generalized))
  {
    bias_count_ = 0;
    last_input_ = input;
  }
  const bool had_history = have_history_, had_older = have_older_;
  const int bias_count = bias_count_;
  saved_velocities_ = previous_stage_velocities_;
  saved_older_ = older_stage_velocities_;
  saved_biases_ = biases_;
  const double saved_step = previous_step_, saved_older_step = older_step_;
  seed_velocity_ = velocity;
  try
  {
    // Yoshida's triple jump for the constrained step of order 4: steps of h / (2 - 2^(1/3)),
    // -2^(1/3) h / (2 - 2^(1/3)) and h / (2 - 2^(1/3)).
    const double cbrt2 = std::cbrt(2.0);
    const double outer = 1.0 / (2.0 - cbrt2), inner = -cbrt2 / (2.0 - cbrt2);
    for (long k = 0; k < steps; ++k)
    {
      const double tk = t + static_cast<double>(k) * h;
      if (m_ == 0)
        step(tk, h, input, q_new, p_new, work_new, action_new);
      else if (options_.variational_order == 4)
      {
        constrainedStep(tk, outer * h, input, q_new, p_new, work_new, action_new);
        constrainedStep(tk + outer * h, inner * h, input, q_new, p_new, work_new, action_new);
        constrainedStep(tk + (outer + inner) * h, outer * h, input, q_new, p_new, work_new, action_new);
      }
      else
        constrainedStep(tk, h, input, q_new, p_new, work_new, action_new);
    }
  }
  catch (...)
  {
    have_history_ = had_history;
    have_older_ = had_older;
    bias_count_ = bias_count;
    biases_ = saved_biases_;
    previous_stage_velocities_ = saved_velocities_;
    older_stage_velocities_ = saved_older_;
    previous_step_ = saved_step;
    older_step_ = saved_older_step;
    throw;
  }
  q = q_new;
  p = p_new;
  work = work_new;
  action = action_new;
}

}  // namespace lagrangian_sim
