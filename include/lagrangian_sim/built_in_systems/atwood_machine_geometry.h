// Atwood's machine's tf frames and rviz shapes, sized from its parameters (its physics is in atwood_machine.h).
#pragma once

#include <cmath>
#include <vector>

#include "lagrangian_sim/built_in_systems/atwood_machine.h"

namespace lagrangian_sim
{
template <>
struct SystemGeometry<AtwoodMachine<double>>
{
  /// pulley: fixed at the root; mass1 slides z down from x = -R; mass2 hangs at x = +R, l below the pulley, and rises
  /// by z (a mimic of the joint z in the URDF).
  static std::vector<FrameInfo> frames(const AtwoodMachine<double>& s)
  {
    const double r = s.pulley_radius, l = s.rope_length;
    return {{"pulley", "", -1, FrameInfo::kFixed, -1, {{0, 0, 0}}, {{0, 0, 0}}},
            {"mass1", "pulley", 0, FrameInfo::kPrismatic, 0, {{-r, 0, 0}}, {{0, 0, -1}}, {{0, l}}},
            {"mass2", "pulley", 1, FrameInfo::kPrismatic, 0, {{r, 0, -l}}, {{0, 0, 1}}, {{0, l}}}};
  }

  /// The pulley wheel (radius R), the rope over it, and both masses (cubes of their mass at `density`).
  static std::vector<VisualInfo> visuals(const AtwoodMachine<double>& s, double density)
  {
    const double r = s.pulley_radius;
    const auto cube = [&](double m) { return std::cbrt(m / density); };
    const double c1 = cube(s.mass1), c2 = cube(s.mass2);
    return {
        {"pulley", VisualInfo::kCylinder, "pulley", "", {2.0 * r, 2.0 * r, 0.2 * r}, {0.5f, 0.5f, 0.5f, 1.0f}, false},
        {"rope", VisualInfo::kRope, "mass1", "mass2", {0.01, 2.0 * r, 0.0}, {0.8f, 0.8f, 0.8f, 1.0f}, false},
        {"mass1", VisualInfo::kBox, "mass1", "", {c1, c1, c1}, {0.2f, 0.4f, 0.9f, 1.0f}, true},
        {"mass2", VisualInfo::kBox, "mass2", "", {c2, c2, c2}, {0.9f, 0.2f, 0.2f, 1.0f}, true},
    };
  }
};

}  // namespace lagrangian_sim
