// The spring pendulum (notes, "Spring-Pendulum Example"; conventions of docs/errata.md).
//
// A bead of mass m slides on a massless rod pivoted at the origin and is held by a spring of stiffness k and rest
// length r_0 (the notes take r_0 = 0). Coordinates q = (r, theta): r > 0 is the distance from the pivot, theta the rod
// angle from the DOWNWARD vertical, positive toward +x. N = 1, K_H = 0, M = 2.
//
// The notes derive the motion twice: with the spring in U (U = k (r - r_0)^2 / 2 - m g r cos(theta)), and with the
// spring as an applied force F = -k (r - r_0) e_r (U_0 = -m g r cos(theta), Q_r = -k (r - r_0); docs/errata.md item 6).
// Both are kept, selected by spring_model; they must give the same motion.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
enum class SpringModel
{
  kPotential,     ///< spring energy in U
  kAppliedForce,  ///< spring as an applied force, Q_r = -k (r - r_0)
};

/// "potential" or "applied_force"; throws std::invalid_argument naming the parameter otherwise.
inline SpringModel parseSpringModel(const std::string& name)
{
  if (name == "potential")
    return SpringModel::kPotential;
  if (name == "applied_force")
    return SpringModel::kAppliedForce;
  throw std::invalid_argument(
      "spring_pendulum: parameter 'spring_model' must be 'potential' or 'applied_force', got '" + name + "'");
}
inline const char* toString(SpringModel model)
{
  return model == SpringModel::kPotential ? "potential" : "applied_force";
}

template <class P>
struct SpringPendulumCartesian;

template <class P = double>
struct SpringPendulum
{
  /// The same system in the Cartesian coordinates of the bead (no constraint to keep).
  using ConstrainedFormulation = SpringPendulumCartesian<P>;

  static constexpr const char* kName = "spring_pendulum";
  static constexpr const char* kTitle = "Spring pendulum";
  static constexpr int kDof = 2;
  static constexpr int kParticles = 1;
  static constexpr int kInputs = 2;
  static constexpr int kEliminatedConstraints = 0;

  /// An initial state to start from, and what it does.
  static constexpr const char* kDefaultStateDescription =
      "stretched and swung out: radial and angular oscillations together";
  static constexpr std::array<double, kDof> kDefaultPosition{{1.0, 0.5}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0, 0.0}};

  P mass;         ///< m, kg
  P stiffness;    ///< k, N/m
  P rest_length;  ///< r_0, m
  P gravity;      ///< g, m/s^2
  SpringModel spring_model;

  /// Every parameter and option at its default, from the tables below (the one place the defaults are written).
  SpringPendulum() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"r", "m", "distance of the bead from the pivot (> 0)"},
                                                     {"theta", "rad",
                                                      "rod angle from the downward vertical, "
                                                      "positive toward +x"}}};
    return c;
  }
  static const std::array<ParticleInfo, kParticles>& particles()
  {
    static const std::array<ParticleInfo, kParticles> p{{{"bead", "the bead, at r e_r"}}};
    return p;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{
        {{"F_x", "N", "horizontal force on the bead (+x)"}, {"F_y", "N", "vertical force on the bead (up)"}}};
    return u;
  }
  static const std::array<ParameterInfo<SpringPendulum, P>, 4>& parameters()
  {
    static const std::array<ParameterInfo<SpringPendulum, P>, 4> t{{
        {"mass", "m", "kg", 1.0, ParameterDomain::kPositive, "mass of the bead", &SpringPendulum::mass},
        {"stiffness", "k", "N/m", 20.0, ParameterDomain::kPositive, "spring stiffness", &SpringPendulum::stiffness},
        {"rest_length", "r_0", "m", 0.0, ParameterDomain::kNonNegative, "spring rest length (0 in the notes)",
         &SpringPendulum::rest_length},
        {"gravity", "g", "m/s^2", 9.81, ParameterDomain::kNonNegative, "gravitational acceleration",
         &SpringPendulum::gravity},
    }};
    return t;
  }

  static const std::array<OptionInfo<SpringPendulum>, 1>& options()
  {
    static const std::array<OptionInfo<SpringPendulum>, 1> o{{
        {"spring_model", "potential", "'potential' or 'applied_force'",
         "the spring in U, or as the applied force Q_r = -k (r - r_0) (the notes' two formulations)",
         [](SpringPendulum& s, const std::string& v) { s.spring_model = parseSpringModel(v); },
         [](const SpringPendulum& s) { return toString(s.spring_model); }},
    }};
    return o;
  }

  std::array<P, kParticles> masses() const { return {mass}; }

  // r = r e_r with e_r = sin(theta) e_x - cos(theta) e_y.
  template <class S>
  std::array<Vec2<S>, kParticles> positions(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    const S& r = q[0];
    const S& theta = q[1];
    return {{{r * sin(theta), -r * cos(theta)}}};
  }

  // U = k (r - r_0)^2 / 2 - m g r cos(theta), or only the gravity term when the spring is an applied force.
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::cos;
    const S& r = q[0];
    const S gravity_term = -mass * gravity * r * cos(q[1]);
    if (spring_model == SpringModel::kAppliedForce)
      return gravity_term;
    const S stretch = r - rest_length;
    return stiffness * stretch * stretch / 2 + gravity_term;  // exact halves: the definition is also symbolic
  }

  // The input force (F_x, F_y) on the bead, plus -k (r - r_0) e_r when the spring is an applied force.
  template <class S>
  std::array<Vec2<S>, kParticles> appliedForces(const std::array<S, kDof>& q, const std::array<S, kDof>& /*qd*/,
                                                const std::array<S, kInputs>& u) const
  {
    if (spring_model == SpringModel::kPotential)
      return {{{u[0], u[1]}}};
    using std::cos;
    using std::sin;
    const S tension = -stiffness * (q[0] - rest_length);
    return {{{u[0] + tension * sin(q[1]), u[1] - tension * cos(q[1])}}};
  }

  void validate() const { validateParameters(*this); }

  static std::string domainViolation(const std::array<double, kDof>& q)
  {
    if (q[0] > 0.0)
      return {};
    std::ostringstream msg;
    msg << "r = " << q[0] << " m: the spring pendulum needs r > 0 (the polar coordinates are singular at the pivot)";
    return msg.str();
  }
};

/// The constrained formulation (notes, "Lagrange multipliers"): q = (x, y), the bead's Cartesian coordinates. The
/// spring pendulum has no holonomic constraint (K_H = 0), so there is no multiplier: the method degenerates to the
/// Euler-Lagrange equations in Cartesian coordinates. Same parameters, option, particle and inputs.
template <class P = double>
struct SpringPendulumCartesian : SpringPendulum<P>
{
  using Minimal = SpringPendulum<P>;
  static constexpr int kConstraints = 0;

  static const std::array<CoordinateInfo, 2>& coordinates()
  {
    static const std::array<CoordinateInfo, 2> c{
        {{"x", "m", "bead position (+x)"}, {"y", "m", "bead height above the pivot (up)"}}};
    return c;
  }
  static const std::array<ConstraintInfo, 0>& constraintInfo()
  {
    static const std::array<ConstraintInfo, 0> c{};
    return c;
  }

  template <class S>
  std::array<Vec2<S>, 1> positions(const std::array<S, 2>& q) const
  {
    return {{{q[0], q[1]}}};
  }
  // U = k (|r| - r_0)^2 / 2 + m g y, or only m g y when the spring is an applied force.
  template <class S>
  S potential(const std::array<S, 2>& q) const
  {
    using std::sqrt;
    const S gravity_term = this->mass * this->gravity * q[1];
    if (this->spring_model == SpringModel::kAppliedForce)
      return gravity_term;
    const S stretch = sqrt(q[0] * q[0] + q[1] * q[1]) - this->rest_length;
    return this->stiffness * stretch * stretch / 2 + gravity_term;
  }
  // The input force, plus -k (|r| - r_0) r / |r| when the spring is an applied force.
  template <class S>
  std::array<Vec2<S>, 1> appliedForces(const std::array<S, 2>& q, const std::array<S, 2>& /*qd*/,
                                       const std::array<S, 2>& u) const
  {
    if (this->spring_model == SpringModel::kPotential)
      return {{{u[0], u[1]}}};
    using std::sqrt;
    const S r = sqrt(q[0] * q[0] + q[1] * q[1]);
    const S pull = -this->stiffness * (r - this->rest_length) / r;
    return {{{u[0] + pull * q[0], u[1] + pull * q[1]}}};
  }
  template <class S>
  std::array<S, 0> constraints(const std::array<S, 2>& /*q*/) const
  {
    return {};
  }
  template <class S>
  static std::array<std::array<S, 2>, 0> constraintForceDirections(const std::array<S, 2>& /*q*/)
  {
    return {};
  }
  // The minimal formulation's r > 0.
  static std::string domainViolation(const std::array<double, 2>& q)
  {
    return Minimal::domainViolation({{std::hypot(q[0], q[1]), 0.0}});
  }
};

}  // namespace lagrangian_sim
