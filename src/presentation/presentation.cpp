#include "lagrangian_sim/presentation/presentation.h"

#include <algorithm>

namespace lagrangian_sim
{
namespace
{
// The shape of a body in space (not a rod, drawn as in the plane) in its own axes.
VisualInfo spatialBodyVisual(const BodyInfo& body, const std::array<float, 4>& color)
{
  const std::array<double, 3>& s = body.size;
  switch (body.shape)
  {
    case BodyInfo::kDisk:
      return {
          body.name, VisualInfo::kAxialCylinder, body.name, "", {2.0 * s[0], 0.0, std::max(0.02, 0.2 * s[0])}, color,
          true};
    case BodyInfo::kCylinder:
      return {body.name, VisualInfo::kAxialCylinder, body.name, "", {2.0 * s[0], 0.0, s[1]}, color, true};
    case BodyInfo::kSphere:
      return {body.name, VisualInfo::kSphere, body.name, "", {2.0 * s[0], 0.0, 0.0}, color, true};
    default:
      return {body.name, VisualInfo::kBox, body.name, "", s, color, true};
  }
}
}  // namespace

std::vector<VisualInfo> particleVisuals(const SystemDescription& description, const std::vector<double>& masses,
                                        const std::vector<std::array<std::string, 2>>& links, double density)
{
  // A few distinct colours, in the particles' order.
  static constexpr std::array<std::array<float, 4>, 4> kColors{
      {{0.9f, 0.2f, 0.2f, 1.0f}, {0.2f, 0.4f, 0.9f, 1.0f}, {0.2f, 0.7f, 0.3f, 1.0f}, {0.9f, 0.7f, 0.1f, 1.0f}}};
  // Sized from the largest particle, so that a rod stays visible beside it.
  double largest = 0.0;
  for (double m : masses)
    largest = std::max(largest, m > 0.0 ? sphereDiameter(m, density) : 0.0);
  std::vector<VisualInfo> out;
  for (const auto& link : links)
    out.push_back({"link_" + (link[0].empty() ? std::string("origin") : link[0]) + "_" + link[1],
                   VisualInfo::kLink,
                   link[0],
                   link[1],
                   {0.1 * (largest > 0.0 ? largest : 0.1), 0.0, 0.0},
                   {0.8f, 0.8f, 0.8f, 1.0f},
                   false});
  for (int i = 0; i < static_cast<int>(description.particles.size()); ++i)
  {
    const double d = masses[i] > 0.0 ? sphereDiameter(masses[i], density) : 0.02;
    const std::string& name = description.particles[i].name;
    out.push_back({name, VisualInfo::kSphere, name, "", {d, 0.0, 0.0}, kColors[i % kColors.size()], true});
  }
  // A planar body's frame has its x axis along the body's and its z axis along the body's y (the notes' plane is the
  // world x-z plane): a rod lies along z, a disk's axle along y. A body in space's frame is its own axes: a rod, a
  // disk's axle and a cylinder lie along z.
  const int particles = static_cast<int>(description.particles.size());
  for (int b = 0; b < static_cast<int>(description.bodies.size()); ++b)
  {
    const BodyInfo& body = description.bodies[b];
    const auto color = kColors[(particles + b) % kColors.size()];
    const double mass = static_cast<size_t>(particles + b) < masses.size() ? masses[particles + b] : 0.0;
    const double w = body.size[0], h = body.size[1];
    if (body.spatial && body.shape != BodyInfo::kRod && body.shape != BodyInfo::kNone)
    {
      out.push_back(spatialBodyVisual(body, color));
      continue;
    }
    switch (body.shape)
    {
      case BodyInfo::kRod:
        out.push_back({body.name,
                       VisualInfo::kBox,
                       body.name,
                       "",
                       {std::max(0.02, 0.04 * w), std::max(0.02, 0.04 * w), w},
                       color,
                       true});
        break;
      case BodyInfo::kDisk:
        out.push_back(
            {body.name, VisualInfo::kCylinder, body.name, "", {2.0 * w, 0.0, std::max(0.02, 0.2 * w)}, color, true});
        break;
      case BodyInfo::kBox:
        out.push_back(
            {body.name, VisualInfo::kBox, body.name, "", {w, std::max(0.02, 0.2 * std::max(w, h)), h}, color, true});
        break;
      case BodyInfo::kCylinder:
      case BodyInfo::kSphere:  // only in space
      case BodyInfo::kNone:
        out.push_back({body.name,
                       VisualInfo::kSphere,
                       body.name,
                       "",
                       {mass > 0.0 ? sphereDiameter(mass, density) : 0.02, 0.0, 0.0},
                       color,
                       true});
        break;
    }
  }
  return out;
}

}  // namespace lagrangian_sim
