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

#include "lagrangian_sim/system.h"

namespace lagrangian_sim
{
template <class P = double>
struct CartPendulum
{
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

}  // namespace lagrangian_sim
