#include "rk4_integrator.h"

#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
// step was validated where it entered, by makeIntegrator (IntegratorOptions::validate).
Rk4Integrator::Rk4Integrator(double step, OdeSystem& system) : step_(step), system_(system)
{
  // A fixed step has no error control to locate a zero with: the events are for the integrators that have one.
  if (system_.eventCount() > 0)
    throw std::invalid_argument(
        "integrator 'rk4' locates no events (its fixed steps have no error control to find "
        "a zero with): use 'cvode_adams', 'cvode_bdf' or 'ida'");
  const int n = system_.dimension();
  x_ = k1_ = k2_ = k3_ = k4_ = tmp_ = Eigen::VectorXd::Zero(n);
}

void Rk4Integrator::initialize(double t0, const Eigen::VectorXd& x0)
{
  t_ = t0;
  x_ = x0;
}

void Rk4Integrator::evaluate(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot)
{
  ++evaluations_;
  try
  {
    system_.rhs(t, x.data(), xdot.data());
  }
  catch (const std::exception& e)
  {
    std::ostringstream msg;
    msg << "rk4: right-hand side failed at t = " << t << " s: " << e.what();
    throw IntegrationError(msg.str());
  }
}

double Rk4Integrator::advance(double t_out, Eigen::VectorXd& x)
{
  const double span = t_out - t_;
  if (span < 0.0)
    throw IntegrationError("rk4: cannot advance backwards in time");
  // Equal steps no longer than step_ that land on t_out exactly; the tolerance avoids an extra sliver step when
  // span is a multiple of step_ up to rounding.
  const long steps = span > 0.0 ? static_cast<long>(std::ceil(span / step_ * (1.0 - 1e-12))) : 0;
  const double h = steps > 0 ? span / static_cast<double>(steps) : 0.0;
  const double t_start = t_;
  for (long s = 0; s < steps; ++s)
  {
    const double t = t_start + static_cast<double>(s) * h;
    evaluate(t, x_, k1_);
    tmp_ = x_ + 0.5 * h * k1_;
    evaluate(t + 0.5 * h, tmp_, k2_);
    tmp_ = x_ + 0.5 * h * k2_;
    evaluate(t + 0.5 * h, tmp_, k3_);
    tmp_ = x_ + h * k3_;
    evaluate(t + h, tmp_, k4_);
    x_ += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    if (!x_.allFinite())
    {
      std::ostringstream msg;
      msg << "rk4: the state became non-finite at t = " << t + h << " s (step " << h << " s too large?)";
      throw IntegrationError(msg.str());
    }
  }
  t_ = t_out;
  x = x_;
  return t_;
}

}  // namespace lagrangian_sim
