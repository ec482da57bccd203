#include "dae_form.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
DaeForm::DaeForm(const IntegratorOptions& options, const Model& model, ModelWorkspace& workspace,
                 const EventFunctions& events)
    : IntegrationForm(model, workspace,
                      2 * model.coordinateCount() + 2 + 2 * model.constraintCount() + model.velocityConstraintCount()),
      m_(model.constraintCount()),
      s_(model.velocityConstraintCount()),
      events_(events),
      yp_(Eigen::VectorXd::Zero(x_.size())),
      contact_force_(Eigen::VectorXd::Zero(n_)),
      g_(Eigen::MatrixXd::Zero(m_, n_)),
      f_(Eigen::VectorXd::Zero(m_)),
      hessians_(Eigen::VectorXd::Zero(m_ * n_ * n_)),
      a_(Eigen::MatrixXd::Zero(s_, n_)),
      c_dq_(Eigen::MatrixXd::Zero(s_, n_)),
      c_(Eigen::VectorXd::Zero(s_)),
      a_derivatives_(Eigen::VectorXd::Zero(s_ * n_ * n_))
{
  integrator_ = makeDaeIntegrator(options, *this);
}

void DaeForm::load(const State& state, double t)
{
  IntegrationForm::load(state, t);
  x_.tail(2 * m_ + s_).setZero();
}

void DaeForm::start(double t, const Input& input)
{
  input_ = &input;
  try
  {
    consistentDerivative(t, input, x_, yp_);
  }
  catch (const std::exception& e)
  {
    throw IntegrationError(model_.description().name + ": no consistent initial values at t = " + std::to_string(t) +
                           " s: " + e.what());
  }
  integrator_->initialize(t, x_, yp_);
}

double DaeForm::step(double, double t_out, const Input& input)
{
  input_ = &input;
  return integrator_->advance(t_out, pending_);
}

void DaeForm::differentialEntries(double* id) const
{
  const int size = dimension();
  for (int i = 0; i < size; ++i)
    id[i] = i < 2 * n_ + 2 ? 1.0 : 0.0;
}

void DaeForm::consistentDerivative(double t, const Input& input, Eigen::VectorXd& y, Eigen::VectorXd& yp) const
{
  // On f = 0, G q' = 0 and A q' + a0 = 0 (the state was set from a minimal one, or is where IDA left it): q' = v, v',
  // lambda and nu from the KKT system (constrainedDynamics), W' = Q . v, A' = L, and mu = 0.
  const State s{y.head(n_), y.segment(n_, n_)};
  // The active contacts' force enters as a generalised force beside Q: the kept constraints' multipliers are then
  // those that hold them with the contacts held too.
  Input held = input;
  Eigen::VectorXd contact(n_);
  if (hold_ && hold_(t, s.position.data(), s.velocity.data(), nullptr, contact.data()))
  {
    if (held.generalized.size() == 0)
      held.generalized = Eigen::VectorXd::Zero(n_);
    held.generalized += contact;
  }
  const ConstrainedAcceleration c = constrainedDynamics(model_, t, s, held);
  const Dynamics d = model_.dynamics(s, t, input);
  yp.setZero(dimension());
  yp.head(n_) = s.velocity;
  yp.segment(n_, n_) = c.acceleration;
  yp[2 * n_] = d.generalized_force.dot(s.velocity);
  yp[2 * n_ + 1] = d.lagrangian;
  y.segment(2 * n_ + 2, m_) = c.multipliers.head(m_);
  y.segment(2 * n_ + 2 + m_, m_).setZero();
  y.tail(s_) = c.multipliers.tail(s_);
}

void DaeForm::residual(double t, const double* y, const double* yp, double* r)
{
  const double* q = y;
  const double* v = y + n_;
  const double* lambda = y + 2 * n_ + 2;
  const double* mu = lambda + m_;
  const double* nu = mu + m_;
  model_.inverseDynamics(workspace_, q, v, t, yp + n_, input_->applied.data(), input_->generalized.data(), false,
                         inverse_);
  if (m_ > 0)
    model_.constraints(workspace_, q, nullptr, f_.data(), g_.data(), nullptr);
  if (s_ > 0)
    model_.velocityConstraints(workspace_, q, v, t, c_.data(), a_.data(), nullptr, nullptr);
  contactForce(t, q, v);
  double power = 0.0;
  for (int j = 0; j < n_; ++j)
  {
    double rq = yp[j] - v[j], rv = inverse_.residual[j];
    for (int k = 0; k < m_; ++k)
    {
      rq -= g_(k, j) * mu[k];
      rv -= g_(k, j) * lambda[k];
    }
    for (int k = 0; k < s_; ++k)
      rv -= a_(k, j) * nu[k];
    rv -= contact_force_[j];  // no work: W' stays Q . v
    r[j] = rq;
    r[n_ + j] = rv;
    power += inverse_.generalized_force[j] * v[j];
  }
  r[2 * n_] = yp[2 * n_] - power;
  r[2 * n_ + 1] = yp[2 * n_ + 1] - inverse_.lagrangian;
  for (int k = 0; k < m_; ++k)
  {
    double gv = 0.0;
    for (int j = 0; j < n_; ++j)
      gv += g_(k, j) * v[j];
    r[2 * n_ + 2 + k] = gv;
    r[2 * n_ + 2 + m_ + k] = f_[k];
  }
  for (int k = 0; k < s_; ++k)
    r[2 * n_ + 2 + 2 * m_ + k] = c_[k];
  const int size = dimension();
  for (int i = 0; i < size; ++i)
    if (!(std::abs(r[i]) <= Simulation::kMaxDerivative))
      throw std::domain_error(model_.description().name + ": the residual of the constrained equations is " +
                              std::to_string(r[i]) + " at t = " + std::to_string(t) + " s");
}

void DaeForm::contactForce(double t, const double* q, const double* v)
{
  if (!hold_ || !hold_(t, q, v, nullptr, contact_force_.data()))
    contact_force_.setZero();
}

void DaeForm::contactJacobian(double t, const double* y, Eigen::Ref<Eigen::MatrixXd> J)
{
  if (!hold_ || !hold_(t, y, y + n_, nullptr, contact_force_.data()))
    return;
  const Eigen::VectorXd base = contact_force_;
  Eigen::VectorXd moved = Eigen::Map<const Eigen::VectorXd>(y, 2 * n_);
  for (int c = 0; c < 2 * n_; ++c)
  {
    const double h = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(y[c]));
    moved[c] = y[c] + h;
    contactForce(t, moved.data(), moved.data() + n_);
    moved[c] = y[c];
    J.col(c).segment(n_, n_) -= (contact_force_ - base) / h;
  }
  contact_force_ = base;
}

void DaeForm::jacobian(double t, const double* y, const double* yp, double cj, double* jac)
{
  // dF/dy + cj dF/dy' of residual() block by block, from the model's exact derivatives: d tau/d(q, v) and M, the
  // constraints' Hessians for d(G^T lambda)/dq, d(G^T mu)/dq and d(G v)/dq.
  const double* v = y + n_;
  const double* lambda = y + 2 * n_ + 2;
  const double* mu = lambda + m_;
  const double* nu = mu + m_;
  model_.inverseDynamics(workspace_, y, v, t, yp + n_, input_->applied.data(), input_->generalized.data(), true,
                         inverse_);
  if (m_ > 0)
  {
    model_.constraints(workspace_, y, nullptr, nullptr, g_.data(), nullptr);
    model_.constraintHessians(workspace_, y, hessians_.data());
  }
  if (s_ > 0)
  {
    model_.velocityConstraints(workspace_, y, v, t, nullptr, a_.data(), nullptr, c_dq_.data());
    model_.velocityConstraintCoefficientDerivatives(workspace_, y, t, a_derivatives_.data());
  }
  const int size = dimension();
  const int w = 2 * n_, a = 2 * n_ + 1, l0 = 2 * n_ + 2, m0 = l0 + m_, n0 = m0 + m_;
  Eigen::Map<Eigen::MatrixXd> J(jac, size, size);
  J.setZero();
  const auto hessian = [&](int k, int i, int j) { return hessians_[k * n_ * n_ + j * n_ + i]; };
  for (int j = 0; j < n_; ++j)
  {
    J(j, j) += cj;
    J(j, n_ + j) = -1.0;
    for (int i = 0; i < n_; ++i)
    {
      double dq_mu = 0.0, dq_lambda = 0.0;
      for (int k = 0; k < m_; ++k)
      {
        dq_mu += mu[k] * hessian(k, j, i);
        dq_lambda += lambda[k] * hessian(k, j, i);
      }
      for (int k = 0; k < s_; ++k)
        dq_lambda += nu[k] * a_derivatives_[k * n_ * n_ + i * n_ + j];  // d(A^T nu)_j/dq_i
      J(j, i) -= dq_mu;
      J(n_ + j, i) = inverse_.residual_derivatives(j, i) - dq_lambda;
      J(n_ + j, n_ + i) = inverse_.residual_derivatives(j, n_ + i) + cj * inverse_.mass_matrix(j, i);
    }
    for (int k = 0; k < m_; ++k)
    {
      J(j, m0 + k) = -g_(k, j);
      J(n_ + j, l0 + k) = -g_(k, j);
    }
    for (int k = 0; k < s_; ++k)
      J(n_ + j, n0 + k) = -a_(k, j);
  }
  for (int i = 0; i < 2 * n_; ++i)
  {
    double power = i >= n_ ? inverse_.generalized_force[i - n_] : 0.0;
    for (int j = 0; j < n_; ++j)
      power += inverse_.generalized_force_derivatives(j, i) * v[j];
    J(w, i) = -power;
    J(a, i) = -inverse_.lagrangian_derivatives[i];
  }
  J(w, w) = cj;
  J(a, a) = cj;
  for (int k = 0; k < m_; ++k)
    for (int i = 0; i < n_; ++i)
    {
      double d_gv = 0.0;
      for (int j = 0; j < n_; ++j)
        d_gv += hessian(k, j, i) * v[j];
      J(l0 + k, i) = d_gv;
      J(l0 + k, n_ + i) = g_(k, i);
      J(m0 + k, i) = g_(k, i);
    }
  for (int k = 0; k < s_; ++k)
    for (int i = 0; i < n_; ++i)
    {
      J(n0 + k, i) = c_dq_(k, i);
      J(n0 + k, n_ + i) = a_(k, i);
    }
  if (hold_)
    contactJacobian(t, y, J);
}

}  // namespace lagrangian_sim
