#include "lagrangian_sim/model/kinematic_tree.h"

#include "lagrangian_sim/model/inertia.h"

#include <cmath>
#include <set>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
constexpr double kTolerance = 1e-9;

bool isRotation(const std::array<double, 9>& r)
{
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      double s = 0.0;
      for (int k = 0; k < 3; ++k)
        s += r[3 * k + i] * r[3 * k + j];
      if (std::abs(s - (i == j ? 1.0 : 0.0)) > kTolerance)
        return false;
    }
  const double det =
      r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) + r[2] * (r[3] * r[7] - r[4] * r[6]);
  return std::abs(det - 1.0) <= kTolerance;
}

}  // namespace

template <>
void KinematicTree::validate() const
{
  std::set<std::string> links_seen, joints_seen;
  for (std::size_t i = 0; i < links.size(); ++i)
  {
    const TreeLink& l = links[i];
    const std::string what = name + ": link '" + l.name + "' (" + std::to_string(i) + ")";
    if (l.name.empty() || l.joint.empty())
      throw std::invalid_argument(what + " needs a name and a joint name");
    if (!links_seen.insert(l.name).second)
      throw std::invalid_argument(what + ": the link name is given twice");
    if (!joints_seen.insert(l.joint).second)
      throw std::invalid_argument(what + ": the joint name '" + l.joint + "' is given twice");
    if (l.parent < -1 || l.parent >= static_cast<int>(i))
      throw std::invalid_argument(what + ": its parent " + std::to_string(l.parent) +
                                  " is not a link before it (or -1, the world)");
    const double norm = std::sqrt(l.axis[0] * l.axis[0] + l.axis[1] * l.axis[1] + l.axis[2] * l.axis[2]);
    if (!(std::abs(norm - 1.0) <= kTolerance))
      throw std::invalid_argument(what + ": the axis of joint '" + l.joint + "' is not of unit length");
    if (!isRotation(l.origin_rotation))
      throw std::invalid_argument(what + ": the origin rotation of joint '" + l.joint + "' is not a rotation");
    for (double v : l.origin_translation)
      if (!std::isfinite(v))
        throw std::invalid_argument(what + ": the origin of joint '" + l.joint + "' is not finite");
    if (!(l.mass >= 0.0) || !std::isfinite(l.mass))
      throw std::invalid_argument(what + ": the mass must be finite and at least 0");
    for (double v : l.center)
      if (!std::isfinite(v))
        throw std::invalid_argument(what + ": the centre of mass is not finite");
    if (!(l.damping >= 0.0) || !std::isfinite(l.damping))
      throw std::invalid_argument(what + ": the damping of joint '" + l.joint + "' must be finite and at least 0");
    const std::string inertia = inertiaIndefiniteness(l.inertia);
    if (!inertia.empty())
      throw std::invalid_argument(what + ": " + inertia);
    if (l.mimic >= 0 && (l.mimic >= static_cast<int>(links.size()) || l.mimic == static_cast<int>(i) ||
                         links[static_cast<std::size_t>(l.mimic)].mimic >= 0))
      throw std::invalid_argument(what + ": joint '" + l.joint + "' mimics link " + std::to_string(l.mimic) +
                                  ", which is no other link with a coordinate of its own");
    if (!std::isfinite(l.multiplier) || !std::isfinite(l.offset))
      throw std::invalid_argument(what + ": the mimic multiplier and offset of joint '" + l.joint + "' must be finite");
  }
  if (coordinateCount() == 0)
    throw std::invalid_argument(name + ": no joint has a coordinate of its own");
  for (double g : gravity)
    if (!std::isfinite(g))
      throw std::invalid_argument(name + ": the gravity is not finite");
}

}  // namespace lagrangian_sim
