#include "lagrangian_sim/presentation/presentation.h"

#include <algorithm>

namespace lagrangian_sim
{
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
  return out;
}

}  // namespace lagrangian_sim
