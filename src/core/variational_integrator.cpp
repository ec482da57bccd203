#include "variational_integrator.h"

#include <cmath>
#include <sstream>

namespace lagrangian_sim
{
VariationalIntegrator::VariationalIntegrator(const IntegratorOptions& options, const Model& model)
    : options_(options), model_(model), n_(model.dof())
{
  last_velocity_ = Eigen::VectorXd::Zero(n_);
}

Eigen::VectorXd VariationalIntegrator::momentum(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) const
{
  return model_.lagrangianPartials(q, qd, t).dL_dqd;
}

Eigen::VectorXd VariationalIntegrator::velocity(const Eigen::VectorXd& q, const Eigen::VectorXd& p, double t,
                                                const Eigen::VectorXd& guess) const
{
  // p = dL/dq' is linear in q' for L = T - U (one iteration); any L that is regular in q' converges quadratically.
  Eigen::VectorXd v = guess;
  for (int i = 0; i < kMaxIterations; ++i)
  {
    const LagrangianPartials l = model_.lagrangianPartials(q, v, t);
    const Eigen::VectorXd step = l.d2L_dqd2.ldlt().solve(l.dL_dqd - p);
    v -= step;
    if (step.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + v.lpNorm<Eigen::Infinity>()))
      break;
  }
  return v;
}

void VariationalIntegrator::midpointStep(double t, double h, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p,
                                         double& work, double& action)
{
  const double tm = t + h / 2;
  Eigen::VectorXd q1 = q + h * last_velocity_;
  bool converged = false;
  double step_norm = 0.0;
  for (int i = 0; i < kMaxIterations && !converged; ++i)
  {
    model_.discreteStepTerms(tm, h, q.data(), q1.data(), input.applied.data(), input.generalized.data(), true, terms_);
    ++evaluations_;
    residual_ = terms_.momentum - (h / 2) * terms_.force - p;
    const Eigen::VectorXd step = terms_.residual_jacobian.partialPivLu().solve(residual_);
    if (!step.allFinite())
      break;
    q1 -= step;
    step_norm = step.lpNorm<Eigen::Infinity>();
    // Newton converges quadratically on the exact Jacobian: after a correction of 1e-12 the error left is of order
    // 1e-24, far below rounding.
    converged = step_norm <= 1e-12 * (1.0 + q1.lpNorm<Eigen::Infinity>());
  }
  if (!converged || !q1.allFinite())
  {
    std::ostringstream msg;
    msg << model_.description().name << ": the variational integrator's Newton iteration did not converge in "
        << kMaxIterations << " iterations at t = " << t << " s (step " << h << " s, last correction " << step_norm
        << ")";
    throw IntegrationError(msg.str());
  }
  model_.discreteStepTerms(tm, h, q.data(), q1.data(), input.applied.data(), input.generalized.data(), false, terms_);
  // p_k+1 = D2 L_d + F_d^+ = p_k + h (dL/dq + Q) at the solution (the two momentum equations added). Written so, a
  // cyclic coordinate's momentum does not change by a single bit, and the momenta do not pick up the rounding of
  // dL/dq' at q_k+1 (amplified by 1 / h through the velocity (q_k+1 - q_k) / h).
  p += h * terms_.force;
  work += terms_.generalized_force.dot(q1 - q);
  action += h * terms_.lagrangian;
  last_velocity_ = (q1 - q) / h;
  q = q1;
}

void VariationalIntegrator::advance(double t, double t_out, const Input& input, Eigen::VectorXd& q, Eigen::VectorXd& p,
                                    double& work, double& action)
{
  if (!(t_out >= t))
    throw IntegrationError("variational: cannot advance backwards in time");
  if (t_out == t)
    return;
  const long steps = std::max(1L, static_cast<long>(std::ceil((t_out - t) / options_.variational_step - 1e-9)));
  const double h = (t_out - t) / static_cast<double>(steps);
  // Yoshida's triple jump: a symmetric composition of three midpoint steps, order 4.
  const double cbrt2 = std::cbrt(2.0);
  const double outer = 1.0 / (2.0 - cbrt2), inner = -cbrt2 / (2.0 - cbrt2);
  Eigen::VectorXd q_new = q, p_new = p;
  double work_new = work, action_new = action;
  const Eigen::VectorXd saved_velocity = last_velocity_;
  try
  {
    for (long k = 0; k < steps; ++k)
    {
      const double tk = t + static_cast<double>(k) * h;
      if (options_.variational_order == 4)
      {
        midpointStep(tk, outer * h, input, q_new, p_new, work_new, action_new);
        midpointStep(tk + outer * h, inner * h, input, q_new, p_new, work_new, action_new);
        midpointStep(tk + (outer + inner) * h, outer * h, input, q_new, p_new, work_new, action_new);
      }
      else
        midpointStep(tk, h, input, q_new, p_new, work_new, action_new);
    }
  }
  catch (...)
  {
    last_velocity_ = saved_velocity;
    throw;
  }
  q = q_new;
  p = p_new;
  work = work_new;
  action = action_new;
}

}  // namespace lagrangian_sim
