#include "ode_form.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
OdeForm::OdeForm(const IntegratorOptions& options, const Model& model, ModelWorkspace& workspace,
                 const EventFunctions& events)
    : IntegrationForm(model, workspace, 2 * model.coordinateCount() + 2),
      events_(events),
      force_(Eigen::VectorXd::Zero(n_))
{
  integrator_ = makeIntegrator(options, *this);
}

void OdeForm::start(double t, const Input& input)
{
  input_ = &input;
  integrator_->initialize(t, x_);
}

double OdeForm::step(double, double t_out, const Input& input)
{
  input_ = &input;
  return integrator_->advance(t_out, pending_);
}

void OdeForm::firstOrderRhs(double t, const double* x, const double* u, const double* q_direct, double* force,
                            double* xdot) const
{
  double lagrangian = 0.0;
  model_.forwardDynamics(workspace_, x, x + n_, t, u, q_direct, xdot + n_, force, &lagrangian);
  double power = 0.0;
  for (int j = 0; j < n_; ++j)
  {
    xdot[j] = x[n_ + j];
    power += force[j] * x[n_ + j];
  }
  xdot[2 * n_] = power;
  xdot[2 * n_ + 1] = lagrangian;
}

void OdeForm::rhs(double t, const double* x, double* xdot)
{
  firstOrderRhs(t, x, input_->applied.data(), input_->generalized.data(), force_.data(), xdot);
  if (hold_)  // the contact forces do no work along G q' = 0: W' stays Q . q'
    hold_(t, x, x + n_, xdot + n_, nullptr);
  const int size = dimension();
  for (int i = 0; i < size; ++i)
    if (!(std::abs(xdot[i]) <= Simulation::kMaxDerivative))
      std::rethrow_exception(nonFiniteDerivative(t, x, i, xdot[i]));
}

std::exception_ptr OdeForm::nonFiniteDerivative(double t, const double* x, int entry, double value) const
{
  // Which input made it so: with every input zero, is the right-hand side within bounds at the same (t, x)? Then no
  // smaller step can help (an overflowing force, say 1e308 N): a plain error that stops the solver at once, naming
  // the inputs. Otherwise the state itself is where f is undefined: std::domain_error, which lets CVODE try a
  // smaller step.
  const int size = dimension();
  Eigen::VectorXd unforced(size);
  const Input zero = model_.zeroInput();
  Eigen::VectorXd force(n_);
  firstOrderRhs(t, x, zero.applied.data(), zero.generalized.data(), force.data(), unforced.data());
  const SystemDescription& d = model_.description();
  const char* what = entry < 2 * n_ ? (entry < n_ ? "q'" : "q''") : (entry == 2 * n_ ? "the input power" : "L");
  std::ostringstream msg;
  msg << d.name << ": " << what << " = " << value << " is not finite or beyond " << Simulation::kMaxDerivative
      << " in magnitude at t = " << t << " s";
  if (!(unforced.cwiseAbs().maxCoeff() <= Simulation::kMaxDerivative))
    return std::make_exception_ptr(std::domain_error(msg.str()));
  msg << " under the inputs" << describeInputs(model_, *input_)
      << " (within bounds without them): an input too large to "
      << "integrate";
  return std::make_exception_ptr(std::invalid_argument(msg.str()));
}

void OdeForm::jacobian(double t, const double* x, double* jac)
{
  // d/dx of [q', q'', Q . q', L] from the model's exact derivatives of (q'', Q, L) in (q, q'); W and A appear in no
  // right-hand side, so their columns are zero. d(Q . q')/dq' = (dQ/dq')^T q' + Q.
  model_.forwardDynamicsDerivatives(workspace_, x, x + n_, t, input_->applied.data(), input_->generalized.data(),
                                    derivatives_);
  const int size = dimension();
  Eigen::Map<Eigen::MatrixXd> J(jac, size, size);
  J.setZero();
  for (int c = 0; c < 2 * n_; ++c)
  {
    double power = c >= n_ ? derivatives_.generalized_force_value[c - n_] : 0.0;
    for (int j = 0; j < n_; ++j)
    {
      J(n_ + j, c) = derivatives_.acceleration(j, c);
      power += derivatives_.generalized_force(j, c) * x[n_ + j];
    }
    if (c >= n_)
      J(c - n_, c) = 1.0;
    J(2 * n_, c) = power;
    J(2 * n_ + 1, c) = derivatives_.lagrangian[c];
  }
  Eigen::VectorXd qdd(n_);
  if (hold_ && hold_(t, x, x + n_, qdd.data(), nullptr))
    contactJacobian(t, x, J);
}

void OdeForm::contactJacobian(double t, const double* x, Eigen::Ref<Eigen::MatrixXd> J)
{
  // q'' under the contacts' forces depends on (q, q') through M, G and (d2f/dq2)[q', q'] too, which the model's
  // exact derivatives do not carry: its rows are forward differences of the held right side (a Newton matrix need
  // not be exact; it must not leave the contacts' stiffness out). The contact forces do no work: W's row stands.
  const int size = dimension();
  const Eigen::VectorXd force = force_;
  Eigen::VectorXd base(size), moved(size);
  rhs(t, x, base.data());
  Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(x, size);
  for (int c = 0; c < 2 * n_; ++c)
  {
    const double h = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x[c]));
    y[c] = x[c] + h;
    rhs(t, y.data(), moved.data());
    y[c] = x[c];
    J.col(c).segment(n_, n_) = (moved.segment(n_, n_) - base.segment(n_, n_)) / h;
  }
  force_ = force;
}

}  // namespace lagrangian_sim
