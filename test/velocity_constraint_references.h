// Closed forms of two velocity-constraint examples at their files' parameters and initial states
// (system_files/knife_edge.yaml, rolling_disk.yaml), written out here independently of the package, so that the
// offline engine (test_velocity_constraints) and the nodes (rigid_body_<example>.test) are checked against the same
// references.
#pragma once

#include <cmath>

#include <Eigen/Dense>

namespace lagrangian_sim
{
namespace testing
{
/// The skate on the incline (m = 1 kg, alpha = 0.3 rad, g = 9.81), released at x = y = theta = 0 moving downhill at
/// v0 = 1 m/s and turning at w = 2 rad/s. The lateral constraint force passes through the contact point, so
/// theta = w t; along the blade v' = g sin(alpha) cos(w t), so v = v0 + g sin(alpha) sin(w t) / w, and x' = v cos(w t),
/// y' = v sin(w t) integrate to position() (Greenwood, Principles of Dynamics, 6-5). The lateral force keeps it on its
/// curve against gravity's lateral component: nu = m v w + m g sin(alpha) sin(w t).
struct KnifeEdgeReference
{
  double m = 1.0, alpha = 0.3, g = 9.81, v0 = 1.0, w = 2.0;

  double slope() const { return g * std::sin(alpha); }
  double speed(double t) const { return v0 + slope() * std::sin(w * t) / w; }
  Eigen::Vector3d position(double t) const
  {
    return {v0 * std::sin(w * t) / w + slope() * std::pow(std::sin(w * t), 2) / (2 * w * w),
            v0 * (1 - std::cos(w * t)) / w + slope() / w * (t / 2 - std::sin(2 * w * t) / (4 * w)), w * t};
  }
  double lateralForce(double t) const { return m * speed(t) * w + m * slope() * std::sin(w * t); }
};

/// The vertical disk (m = 1 kg, R = 0.3 m) rolling at phi' = 5 rad/s and turning at theta' = 1 rad/s from the origin
/// along e_x: both rates stay constant (no torque about the axle or the vertical: the friction is centripetal, across
/// the heading), and the contact point runs round the circle of radius rho = R phi' / theta' = 1.5 m centred at
/// (0, rho), the friction m (R phi') theta' towards the centre.
struct RollingDiskReference
{
  double m = 1.0, R = 0.3, spin = 5.0, turn = 1.0;

  double radius() const { return R * spin / turn; }
  Eigen::Vector4d position(double t) const
  {
    return {radius() * std::sin(turn * t), radius() * (1 - std::cos(turn * t)), turn * t, spin * t};
  }
  Eigen::Vector2d friction(double t) const
  {
    const double centripetal = m * R * spin * turn;
    return {-centripetal * std::sin(turn * t), centripetal * std::cos(turn * t)};
  }
};

}  // namespace testing
}  // namespace lagrangian_sim
