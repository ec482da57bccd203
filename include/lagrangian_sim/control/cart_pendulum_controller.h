// The cart pendulum's controller, ROS-free: an LQR gain from the exact linearisation at the upright equilibrium
// (theta = 0: the notes' inverted pendulum), and for swing-up the energy-pumping law of Astrom and Furuta
// ("Swinging up a pendulum by energy control", Automatica 36, 2000) until the pendulum enters the LQR's capture
// region. The plant's parameters are read back from the linearisation itself, so that the controller needs nothing
// of the simulator but what a linearize call returns.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace lagrangian_sim
{
enum class ControlMode
{
  kBalance,  ///< LQR inside the capture region, zero force outside
  kSwingUp,  ///< energy pumping outside the capture region, LQR inside
};
/// "balance" or "swing_up"; std::invalid_argument otherwise.
ControlMode parseControlMode(const std::string& name);
const char* toString(ControlMode mode);

/// What an update did.
enum class ControlAction
{
  kBalancing,  ///< LQR
  kPumping,    ///< energy pumping
  kIdle,       ///< outside the capture region in balance mode: zero force
};
const char* toString(ControlAction action);

struct CartPendulumControllerSettings
{
  Eigen::Vector4d q_weights{10.0, 100.0, 1.0, 1.0};  ///< LQR state weights on x, theta, x_dot, theta_dot
  double r_weight = 0.1;                             ///< LQR input weight on F, 1/N^2
  double max_force = 5.0;                            ///< |F| <= max_force, N
  ControlMode mode = ControlMode::kBalance;
  double capture_angle = 0.35;  ///< LQR takes over within |theta| < capture_angle (rad) ...
  double capture_rate = 3.0;    ///< ... and |theta'| < capture_rate (rad/s); it lets go at twice these
  double swing_gain = 40.0;     ///< cart acceleration per joule of energy error while pumping, (m/s^2)/J
  double centering_gain = 1.0;  ///< while pumping, cart acceleration -centering_gain^2 x - 2 centering_gain x'
};

/// The parameters of the cart pendulum read back from A and B's force column at the upright equilibrium:
/// B(2) = 1/m_Q, B(3) = -1/(m_Q l), A(2,1) = -m_p g/m_Q, A(3,1) = (m_Q + m_p) g/(m_Q l) (docs/errata.md item 3).
struct CartPendulumPlant
{
  double cart_mass = 0.0, bob_mass = 0.0, length = 0.0, gravity = 0.0;
};
/// Throws std::invalid_argument when a and b are not the 4 x 4 and 4 x 1 upright linearisation of a cart pendulum.
CartPendulumPlant plantFromLinearization(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

class CartPendulumController
{
public:
  struct Command
  {
    double force = 0.0;  ///< N, saturated
    ControlAction action = ControlAction::kIdle;
    bool saturated = false;     ///< the law asked for more than max_force
    double energy_error = 0.0;  ///< E - E_upright of the pendulum, J
  };

  /// a, b: A and B's force column at the upright equilibrium. Throws std::invalid_argument on bad settings, a
  /// linearisation that is not a cart pendulum's, or weights without a stabilising LQR solution.
  CartPendulumController(const CartPendulumControllerSettings& settings, const Eigen::MatrixXd& a,
                         const Eigen::VectorXd& b);

  /// The force for the state x = (x, theta, x_dot, theta_dot) (theta any angle: wrapped to (-pi, pi]).
  Command update(const Eigen::Vector4d& state);
  /// Forget whether the last update was balancing (after a reset of the plant).
  void restart() { balancing_ = false; }

  const Eigen::RowVector4d& gain() const { return gain_; }
  const CartPendulumPlant& plant() const { return plant_; }
  /// The pendulum's energy 1/2 m_p l^2 theta'^2 + m_p g l cos(theta) less its value upright, J.
  double energyError(const Eigen::Vector4d& state) const;

private:
  CartPendulumControllerSettings settings_;
  CartPendulumPlant plant_;
  Eigen::RowVector4d gain_;
  bool balancing_ = false;
};

}  // namespace lagrangian_sim
