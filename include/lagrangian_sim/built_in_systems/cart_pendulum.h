// The inverted pendulum on a cart (notes, "Ex. Pendulum on a cart"; conventions of docs/errata.md).
//
// A cart Q of mass m_Q runs on the horizontal rail y = 0; a bob P of mass m_p hangs on a massless rod of length l
// pivoted on the cart. Coordinates q = (x, theta): x is the cart position, theta the rod angle from the UPWARD
// vertical, positive toward +x, so theta = 0 is the inverted (unstable) equilibrium and theta = pi the hanging one.
// N = 2 particles, K_H = 2 (y_Q = 0, |P - Q| = l), M = 2N - K_H = 2 degrees of freedom.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
template <class P>
struct CartPendulumCartesian;

template <class P = double>
struct CartPendulum
{
  /// The same system in the Cartesian coordinates of its particles, with both constraints kept.
  using ConstrainedFormulation = CartPendulumCartesian<P>;

  static constexpr const char* kName = "cart_pendulum";
  static constexpr const char* kTitle = "Pendulum on a cart";
  static constexpr int kDof = 2;
  static constexpr int kParticles = 2;
  static constexpr int kInputs = 1;
  static constexpr int kEliminatedConstraints = 2;

  /// An initial state to start from, and what it does.
  static constexpr const char* kDefaultStateDescription =
      "released at rest 0.1 rad from the inverted position: it falls, then swings through the hanging position";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.0, 0.1}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0, 0.0}};

  P cart_mass;  ///< m_Q, kg
  P bob_mass;   ///< m_p, kg
  P length;     ///< l, m
  P gravity;    ///< g, m/s^2

  /// Every parameter and option at its default, from the tables below (the one place the defaults are written).
  CartPendulum() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"x", "m", "cart position along the rail (+x)"},
                                                     {"theta", "rad",
                                                      "rod angle from the upward vertical, "
                                                      "positive toward +x"}}};
    return c;
  }
  static const std::array<ParticleInfo, kParticles>& particles()
  {
    static const std::array<ParticleInfo, kParticles> p{
        {{"cart", "cart Q, on the rail"}, {"bob", "bob P, at the end of the rod"}}};
    return p;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{{{"F", "N", "force on the cart along +x"}}};
    return u;
  }
  static const std::array<ParameterInfo<CartPendulum, P>, 4>& parameters()
  {
    static const std::array<ParameterInfo<CartPendulum, P>, 4> t{{
        {"cart_mass", "m_Q", "kg", 1.0, ParameterDomain::kPositive, "mass of the cart", &CartPendulum::cart_mass},
        {"bob_mass", "m_p", "kg", 0.1, ParameterDomain::kPositive, "mass of the bob", &CartPendulum::bob_mass},
        {"length", "l", "m", 0.5, ParameterDomain::kPositive, "rod length, pivot to bob", &CartPendulum::length},
        {"gravity", "g", "m/s^2", 9.81, ParameterDomain::kNonNegative, "gravitational acceleration",
         &CartPendulum::gravity},
    }};
    return t;
  }

  std::array<P, kParticles> masses() const { return {cart_mass, bob_mass}; }

  // r_Q = x e_x;  r_P = (x + l sin(theta)) e_x + l cos(theta) e_y  (docs/errata.md item 1).
  template <class S>
  std::array<Vec2<S>, kParticles> positions(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    const S& x = q[0];
    const S& theta = q[1];
    return {{{x, S(0)}, {x + length * sin(theta), length * cos(theta)}}};
  }

  // U = m_p g l cos(theta): the cart stays at y = 0.
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::cos;
    return bob_mass * gravity * length * cos(q[1]);
  }

  // F on the cart along +e_x, nothing on the bob: Q_x = F, Q_theta = 0.
  template <class S>
  std::array<Vec2<S>, kParticles> appliedForces(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                                const std::array<S, kInputs>& u) const
  {
    return {{{u[0], S(0)}, {S(0), S(0)}}};
  }

  void validate() const { validateParameters(*this); }
  static std::string domainViolation(const std::array<double, kDof>& /*q*/) { return {}; }
};

/// The constrained formulation (notes, "Lagrange multipliers"): q = (x_Q, y_Q, x_P, y_P), the Cartesian coordinates of
/// the cart and the bob, with the rail y_Q = 0 and the rod |r_P - r_Q| = l kept as constraints (K_H = 2 kept, none
/// eliminated: M = 2N - K_H = 2 as before). Same parameters, particles and input.
template <class P = double>
struct CartPendulumCartesian : CartPendulum<P>
{
  using Minimal = CartPendulum<P>;
  static constexpr int kDof = 4;
  static constexpr int kConstraints = 2;
  static constexpr int kEliminatedConstraints = 0;

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"x_Q", "m", "cart position along the rail (+x)"},
                                                     {"y_Q", "m", "cart height (up; 0 on the rail)"},
                                                     {"x_P", "m", "bob position (+x)"},
                                                     {"y_P", "m", "bob height (up)"}}};
    return c;
  }
  static const std::array<ConstraintInfo, kConstraints>& constraintInfo()
  {
    static const std::array<ConstraintInfo, kConstraints> c{
        {{"rail", "y_Q = 0: the cart stays on the rail", "the upward normal force of the rail on the cart, N"},
         {"rod", "|r_P - r_Q| - l = 0: the rod keeps the bob at l from the pivot",
          "the rod's tension, N: positive when it pulls the bob toward the pivot, negative in compression"}}};
    return c;
  }

  template <class S>
  std::array<Vec2<S>, 2> positions(const std::array<S, kDof>& q) const
  {
    return {{{q[0], q[1]}, {q[2], q[3]}}};
  }
  // U = m_Q g y_Q + m_p g y_P: the cart's weight, which the rail carries, now enters too.
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    return this->gravity * (this->cart_mass * q[1] + this->bob_mass * q[3]);
  }
  template <class S>
  std::array<Vec2<S>, 2> appliedForces(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                       const std::array<S, 1>& u) const
  {
    return {{{u[0], S(0)}, {S(0), S(0)}}};
  }
  template <class S>
  std::array<S, kConstraints> constraints(const std::array<S, kDof>& q) const
  {
    using std::sqrt;
    const S dx = q[2] - q[0], dy = q[3] - q[1];
    return {{q[1], sqrt(dx * dx + dy * dy) - this->length}};
  }
  // The rail's force along +y on the cart; the rod's along the bob's line to the pivot.
  template <class S>
  std::array<std::array<S, kDof>, kConstraints> constraintForceDirections(const std::array<S, kDof>& q) const
  {
    using std::sqrt;
    const S dx = q[0] - q[2], dy = q[1] - q[3], rho = sqrt(dx * dx + dy * dy);
    return {{{S(0), S(1), S(0), S(0)}, {S(0), S(0), dx / rho, dy / rho}}};
  }
  static std::string domainViolation(const std::array<double, kDof>& q)
  {
    if (q[0] != q[2] || q[1] != q[3])
      return {};
    return "the bob is at the pivot: the rod's direction is not defined";
  }
};

}  // namespace lagrangian_sim
