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

#include "lagrangian_sim/system.h"

namespace lagrangian_sim
{
template <class P = double>
struct AtwoodMachine
{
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

}  // namespace lagrangian_sim
