// How a system is shown and driven over ROS, beside its mechanics (Model): its rviz shapes and the message its
// applied-force inputs arrive in. Built with the model, from the same definition and parameters.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
struct Presentation
{
  /// Two inputs that are one force's components in the notes' plane (x, y), which the node takes as a
  /// geometry_msgs/Vector3 (x, z); otherwise several inputs come as one Float64MultiArray in this order.
  bool inputs_are_planar_force = false;
  /// The rviz shapes, sized from the parameters, bodies of their mass at a density (kg/m^3); null: none.
  std::function<std::vector<VisualInfo>(double density)> visuals;

  std::vector<VisualInfo> shapes(double density) const
  {
    return visuals ? visuals(density) : std::vector<VisualInfo>{};
  }
};

/// The shapes of a system that gives none of its own: a sphere per particle (of its mass m_i at `density`, with a
/// trail) at the particle's frame, each rigid body's shape in its frame (turning with it; a sphere of its mass when it
/// has none), and a rod per link (two particles or bodies by name; an empty name is the origin). `masses`: the
/// particles', then the bodies'.
std::vector<VisualInfo> particleVisuals(const SystemDescription& description, const std::vector<double>& masses,
                                        const std::vector<std::array<std::string, 2>>& links, double density);

}  // namespace lagrangian_sim
