#include "lagrangian_sim/control/cart_pendulum_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lagrangian_sim/control/lqr.h"

namespace lagrangian_sim
{
ControlMode parseControlMode(const std::string& name)
{
  if (name == "balance")
    return ControlMode::kBalance;
  if (name == "swing_up")
    return ControlMode::kSwingUp;
  throw std::invalid_argument("'" + name + "': expected 'balance' or 'swing_up'");
}

const char* toString(ControlMode mode)
{
  return mode == ControlMode::kBalance ? "balance" : "swing_up";
}

const char* toString(ControlAction action)
{
  switch (action)
  {
    case ControlAction::kBalancing:
      return "balancing";
    case ControlAction::kPumping:
      return "pumping";
    case ControlAction::kIdle:
      break;
  }
  return "idle";
}

CartPendulumPlant plantFromLinearization(const Eigen::MatrixXd& a, const Eigen::VectorXd& b)
{
  if (a.rows() != 4 || a.cols() != 4 || b.size() != 4)
    throw std::invalid_argument("the linearisation is not a cart pendulum's: A is " + std::to_string(a.rows()) + " x " +
                                std::to_string(a.cols()) + " and B's force column has " + std::to_string(b.size()) +
                                " entries, expected 4 x 4 and 4");
  CartPendulumPlant p;
  p.cart_mass = 1.0 / b[2];
  p.length = -b[2] / b[3];
  p.gravity = p.cart_mass * (a(3, 1) * p.length + a(2, 1));  // (m_Q + m_p) g - m_p g = m_Q g, over m_Q
  p.bob_mass = -a(2, 1) * p.cart_mass / p.gravity;
  if (!(p.cart_mass > 0.0) || !(p.length > 0.0) || !(p.gravity > 0.0) || !(p.bob_mass > 0.0) ||
      !std::isfinite(p.cart_mass + p.length + p.gravity + p.bob_mass))
  {
    std::ostringstream msg;
    msg << "the linearisation is not a cart pendulum's upright one: it gives m_Q = " << p.cart_mass
        << " kg, m_p = " << p.bob_mass << " kg, l = " << p.length << " m, g = " << p.gravity << " m/s^2";
    throw std::invalid_argument(msg.str());
  }
  return p;
}

CartPendulumController::CartPendulumController(const CartPendulumControllerSettings& settings, const Eigen::MatrixXd& a,
                                               const Eigen::VectorXd& b)
    : settings_(settings), plant_(plantFromLinearization(a, b))
{
  const auto positive = [](double v, const char* name)
  {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + " must be positive and finite, got " + std::to_string(v));
  };
  positive(settings.r_weight, "r_weight");
  positive(settings.max_force, "max_force");
  positive(settings.capture_angle, "capture_angle");
  positive(settings.capture_rate, "capture_rate");
  positive(settings.swing_gain, "swing_gain");
  if (!(settings.centering_gain >= 0.0) || !std::isfinite(settings.centering_gain))
    throw std::invalid_argument("centering_gain must be non-negative and finite, got " +
                                std::to_string(settings.centering_gain));
  for (int i = 0; i < 4; ++i)
    if (!(settings.q_weights[i] >= 0.0) || !std::isfinite(settings.q_weights[i]))
      throw std::invalid_argument("q_weights must be four non-negative finite numbers, got " +
                                  std::to_string(settings.q_weights[i]) + " at " + std::to_string(i));
  const RiccatiSolution lqr = solveContinuousRiccati(a, b, settings.q_weights.asDiagonal().toDenseMatrix(),
                                                     Eigen::MatrixXd::Constant(1, 1, settings.r_weight));
  if (!lqr.solved)
    throw std::invalid_argument("no LQR gain for these weights: " + lqr.message);
  gain_ = lqr.gain.row(0);
}

double CartPendulumController::energyError(const Eigen::Vector4d& x) const
{
  const double ml = plant_.bob_mass * plant_.length;
  return 0.5 * ml * plant_.length * x[3] * x[3] + ml * plant_.gravity * (std::cos(x[1]) - 1.0);
}

CartPendulumController::Command CartPendulumController::update(const Eigen::Vector4d& state)
{
  Eigen::Vector4d x = state;
  x[1] = std::atan2(std::sin(state[1]), std::cos(state[1]));  // theta in (-pi, pi]
  const double angle = std::abs(x[1]), rate = std::abs(x[3]);
  const double scale = balancing_ ? 2.0 : 1.0;  // hysteresis: let go only well outside
  balancing_ = angle < scale * settings_.capture_angle && rate < scale * settings_.capture_rate;
  Command c;
  c.energy_error = energyError(x);
  double force = 0.0;
  if (balancing_)
  {
    c.action = ControlAction::kBalancing;
    force = -gain_.dot(x);
  }
  else if (settings_.mode == ControlMode::kSwingUp)
  {
    // dE/dt = -m_p l theta' cos(theta) x'' for the pendulum: a cart acceleration k (E - E_up) sign(theta' cos theta)
    // drives E to E_up (Astrom and Furuta's law), with a weak spring and damper that keep the cart near x = 0.
    c.action = ControlAction::kPumping;
    const double s = x[3] * std::cos(x[1]);
    const double sign = s > 0.0 ? 1.0 : s < 0.0 ? -1.0 : 0.0;
    const double w = settings_.centering_gain;
    const double acceleration = settings_.swing_gain * c.energy_error * sign - w * w * x[0] - 2.0 * w * x[2];
    force = (plant_.cart_mass + plant_.bob_mass) * acceleration;
  }
  c.saturated = std::abs(force) > settings_.max_force;
  c.force = std::clamp(force, -settings_.max_force, settings_.max_force);
  return c;
}

}  // namespace lagrangian_sim
