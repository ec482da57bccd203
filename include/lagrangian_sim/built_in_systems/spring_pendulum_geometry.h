// The spring pendulum's tf frames and rviz shapes, sized from its parameters (its physics is in spring_pendulum.h).
#pragma once

#include <limits>
#include <vector>

#include "lagrangian_sim/built_in_systems/spring_pendulum.h"

namespace lagrangian_sim
{
template <>
struct SystemGeometry<SpringPendulum<double>>
{
  /// spring turns about world -y by theta at the pivot (theta from the downward vertical toward +x is
  /// counter-clockwise in the notes' plane, whose normal e_x x e_y is world -y); the bead slides r along the spring
  /// frame's -z, which then points from the pivot to the bead.
  static std::vector<FrameInfo> frames(const SpringPendulum<double>& /*s*/)
  {
    const double inf = std::numeric_limits<double>::infinity();
    return {{"spring", "", -1, FrameInfo::kRevolute, 1, {{0, 0, 0}}, {{0, -1, 0}}},
            {"bead", "spring", 0, FrameInfo::kPrismatic, 0, {{0, 0, 0}}, {{0, 0, -1}}, {{0, inf}}}};
  }

  /// Pivot, a zig-zag spring to the bead (its 12 coils stretch with r), the bead (a sphere of its mass at `density`).
  static std::vector<VisualInfo> visuals(const SpringPendulum<double>& s, double density)
  {
    const double d = sphereDiameter(s.mass, density);
    return {
        {"pivot", VisualInfo::kSphere, "", "", {0.3 * d, 0.0, 0.0}, {0.5f, 0.5f, 0.5f, 1.0f}, false},
        {"spring", VisualInfo::kSpring, "", "bead", {0.01, 0.4 * d, 12.0}, {0.9f, 0.7f, 0.1f, 1.0f}, false},
        {"bead", VisualInfo::kSphere, "bead", "", {d, 0.0, 0.0}, {0.2f, 0.7f, 0.3f, 1.0f}, true},
    };
  }
};

}  // namespace lagrangian_sim
