// Hand-written closed-form equations of motion from docs/errata.md ("The equations of motion"), solved for
// the accelerations. REFERENCE ONLY: the tests and benchmarks compare the engine against these; the product never
// uses them.
#pragma once

#include <cmath>

#include <Eigen/Dense>

#include "lagrangian_sim/built_in_systems/atwood_machine.h"
#include "lagrangian_sim/built_in_systems/cart_pendulum.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum.h"

namespace lagrangian_sim
{
namespace closed_form
{
// (m_p + m_Q) x'' + m_p l cos(th) th'' - m_p l sin(th) th'^2 = F;  x'' l cos(th) + l^2 th'' - g l sin(th) = 0.
// Eliminating between the two (determinant l^2 (m_Q + m_p sin^2 th)):
inline Eigen::Vector2d cartPendulum(const CartPendulum<>& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                    double force)
{
  const double s = std::sin(q[1]);
  const double c = std::cos(q[1]);
  const double rhs_x = force + p.bob_mass * p.length * s * qd[1] * qd[1];
  const double inv_det = 1.0 / (p.cart_mass + p.bob_mass * s * s);
  const double xdd = (rhs_x - p.bob_mass * p.gravity * s * c) * inv_det;
  const double thdd = ((p.cart_mass + p.bob_mass) * p.gravity * s - c * rhs_x) * inv_det / p.length;
  return {xdd, thdd};
}

// m r'' - m r th'^2 + k (r - r_0) - m g cos(th) = Q_r;  m r^2 th'' + 2 m r r' th' + m g r sin(th) = Q_th, with the
// bead force F mapped by Q_r = F . e_r, Q_th = F . (r e_th).
inline Eigen::Vector2d springPendulum(const SpringPendulum<>& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                      double force_x, double force_y)
{
  const double r = q[0];
  const double s = std::sin(q[1]);
  const double c = std::cos(q[1]);
  const double q_r = force_x * s - force_y * c;
  const double q_th = r * (force_x * c + force_y * s);
  const double rdd = r * qd[1] * qd[1] - p.stiffness / p.mass * (r - p.rest_length) + p.gravity * c + q_r / p.mass;
  const double thdd = (q_th / p.mass - 2.0 * r * qd[0] * qd[1] - p.gravity * r * s) / (r * r);
  return {rdd, thdd};
}

// (m1 + m2) z'' - (m1 - m2) g = F.
inline double atwoodMachine(const AtwoodMachine<>& p, double force)
{
  return ((p.mass1 - p.mass2) * p.gravity + force) / (p.mass1 + p.mass2);
}

}  // namespace closed_form
}  // namespace lagrangian_sim
