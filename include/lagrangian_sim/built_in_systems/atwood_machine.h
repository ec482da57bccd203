// Atwood's machine (notes, "Ex. Atwood's Machine"; conventions of docs/errata.md).
//
// Two masses hang from an ideal (massless, frictionless) pulley on an inextensible rope. The coordinate z is the
// distance of mass 1 below the pulley; mass 2 hangs l - z below it, where l is the length of the two vertical rope
// segments together (the part over the wheel is constant and left out). The notes take gravity along +e_z, downward;
// here both masses are placed in the plane with e_y up, mass 1 at x = -R and mass 2 at x = +R (R the pulley radius,
// which fixes x_1 and x_2 and so does not enter the dynamics).
// N = 2, K_H = 3 (x_1, x_2 fixed, rope length), M = 1.
#pragma once

#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
template <class P>
struct AtwoodMachineCartesian;

template <class P = double>
struct AtwoodMachine
{
  /// The same system in the Cartesian coordinates of its particles, with the three constraints kept.
  using ConstrainedFormulation = AtwoodMachineCartesian<P>;

  static constexpr const char* kName = "atwood_machine";
  static constexpr const char* kTitle = "Atwood's machine";
  static constexpr int kDof = 1;
  static constexpr int kParticles = 2;
  static constexpr int kInputs = 1;
  static constexpr int kEliminatedConstraints = 3;

  /// An initial state to start from, and what it does.
  static constexpr const char* kDefaultStateDescription =
      "mass 1 starts halfway down, thrown upward: it rises for 3.3 s, turns 0.16 m below the pulley and falls to the "
      "end of the rope at t = 8.2 s";
  static constexpr std::array<double, kDof> kDefaultPosition{{1.5}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{-0.8}};

  P mass1;          ///< m_1, kg
  P mass2;          ///< m_2, kg
  P rope_length;    ///< l, m
  P gravity;        ///< g, m/s^2
  P pulley_radius;  ///< R, m (horizontal offset of the two ropes; no effect on the motion)

  /// Every parameter and option at its default, from the tables below (the one place the defaults are written).
  AtwoodMachine() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"z", "m", "depth of mass 1 below the pulley"}}};
    return c;
  }
  static const std::array<ParticleInfo, kParticles>& particles()
  {
    static const std::array<ParticleInfo, kParticles> p{
        {{"mass1", "mass 1, z below the pulley"}, {"mass2", "mass 2, l - z below the pulley"}}};
    return p;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{{{"F", "N", "vertical force on mass 1, downward"}}};
    return u;
  }
  static const std::array<ParameterInfo<AtwoodMachine, P>, 5>& parameters()
  {
    static const std::array<ParameterInfo<AtwoodMachine, P>, 5> t{{
        {"mass1", "m_1", "kg", 1.05, ParameterDomain::kPositive, "mass 1 (coordinate z)", &AtwoodMachine::mass1},
        {"mass2", "m_2", "kg", 1.0, ParameterDomain::kPositive, "mass 2", &AtwoodMachine::mass2},
        {"rope_length", "l", "m", 3.0, ParameterDomain::kPositive, "length of the two vertical rope segments",
         &AtwoodMachine::rope_length},
        {"gravity", "g", "m/s^2", 9.81, ParameterDomain::kNonNegative, "gravitational acceleration",
         &AtwoodMachine::gravity},
        {"pulley_radius", "R", "m", 0.1, ParameterDomain::kPositive,
         "pulley radius: horizontal offset of each rope from the axle", &AtwoodMachine::pulley_radius},
    }};
    return t;
  }

  std::array<P, kParticles> masses() const { return {mass1, mass2}; }

  // r_1 = z e_z, r_2 = (l - z) e_z with e_z = -e_y (down).
  template <class S>
  std::array<Vec2<S>, kParticles> positions(const std::array<S, kDof>& q) const
  {
    const S& z = q[0];
    return {{{S(-pulley_radius), -z}, {S(pulley_radius), z - rope_length}}};
  }

  // U = -m_1 g z - m_2 g (l - z).
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    const S& z = q[0];
    return -mass1 * gravity * z - mass2 * gravity * (rope_length - z);
  }

  // A downward force F on mass 1: Q_z = F.
  template <class S>
  std::array<Vec2<S>, kParticles> appliedForces(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                                const std::array<S, kInputs>& u) const
  {
    return {{{S(0), -u[0]}, {S(0), S(0)}}};
  }

  void validate() const { validateParameters(*this); }

  // Both masses hang below the pulley: 0 <= z <= l. At either end one mass has reached the wheel and the ideal
  // model stops describing the machine.
  std::string domainViolation(const std::array<double, kDof>& q) const
  {
    if (q[0] >= 0.0 && q[0] <= rope_length)
      return {};
    std::ostringstream msg;
    msg << "z = " << q[0] << " m: Atwood's machine needs 0 <= z <= l = " << rope_length
        << " m (a mass has reached the pulley)";
    return msg.str();
  }
};

/// The constrained formulation (notes, "Lagrange multipliers"): q = (x_1, y_1, x_2, y_2), the Cartesian coordinates of
/// the two masses (the pulley's axle at the origin), with the plumb lines x_1 = -R, x_2 = R and the rope
/// (-y_1) + (-y_2) = l kept as constraints (K_H = 3 kept: M = 2N - K_H = 1 as before). Same parameters, particles
/// and input.
template <class P = double>
struct AtwoodMachineCartesian : AtwoodMachine<P>
{
  using Minimal = AtwoodMachine<P>;
  static constexpr int kDof = 4;
  static constexpr int kConstraints = 3;
  static constexpr int kEliminatedConstraints = 0;

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"x_1", "m", "mass 1, horizontal (+x)"},
                                                     {"y_1", "m", "mass 1, height above the axle (up)"},
                                                     {"x_2", "m", "mass 2, horizontal (+x)"},
                                                     {"y_2", "m", "mass 2, height above the axle (up)"}}};
    return c;
  }
  static const std::array<ConstraintInfo, kConstraints>& constraintInfo()
  {
    static const std::array<ConstraintInfo, kConstraints> c{
        {{"mass1_plumb", "x_1 + R = 0: mass 1 hangs plumb below the left side of the wheel",
          "the horizontal reaction on mass 1 (+x), N"},
         {"mass2_plumb", "x_2 - R = 0: mass 2 hangs plumb below the right side of the wheel",
          "the horizontal reaction on mass 2 (+x), N"},
         {"rope", "-y_1 - y_2 - l = 0: the two vertical rope segments add up to l",
          "the rope's tension, N: positive when taut"}}};
    return c;
  }

  template <class S>
  std::array<Vec2<S>, 2> positions(const std::array<S, kDof>& q) const
  {
    return {{{q[0], q[1]}, {q[2], q[3]}}};
  }
  // U = m_1 g y_1 + m_2 g y_2.
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    return this->gravity * (this->mass1 * q[1] + this->mass2 * q[3]);
  }
  template <class S>
  std::array<Vec2<S>, 2> appliedForces(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                       const std::array<S, 1>& u) const
  {
    return {{{S(0), -u[0]}, {S(0), S(0)}}};
  }
  template <class S>
  std::array<S, kConstraints> constraints(const std::array<S, kDof>& q) const
  {
    return {{q[0] + this->pulley_radius, q[2] - this->pulley_radius, -q[1] - q[3] - this->rope_length}};
  }
  // The plumb lines' reactions along +x; the rope's tension as the upward pull on mass 1.
  template <class S>
  static std::array<std::array<S, kDof>, kConstraints> constraintForceDirections(const std::array<S, kDof>& /*q*/)
  {
    return {{{S(1), S(0), S(0), S(0)}, {S(0), S(0), S(1), S(0)}, {S(0), S(1), S(0), S(0)}}};
  }
  // The minimal formulation's 0 <= z <= l, with z = -y_1.
  std::string domainViolation(const std::array<double, kDof>& q) const { return Minimal::domainViolation({{-q[1]}}); }
};

}  // namespace lagrangian_sim
