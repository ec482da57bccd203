#include "lagrangian_sim/presentation/kinematics.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
int frameIndex(const std::vector<FrameInfo>& frames, const std::string& name)
{
  for (size_t i = 0; !name.empty() && i < frames.size(); ++i)
    if (frames[i].name == name)
      return static_cast<int>(i);
  return -1;
}

double jointValue(const FrameInfo& frame, const Eigen::VectorXd& q)
{
  return frame.joint == FrameInfo::kFixed || frame.joint == FrameInfo::kParticle
             ? 0.0
             : frame.multiplier * q[frame.coordinate] + frame.offset;
}

Eigen::Isometry3d jointTransform(const FrameInfo& frame, const Eigen::VectorXd& q,
                                 const std::vector<Eigen::Vector3d>* positions,
                                 const std::vector<Eigen::Matrix3d>* rotations)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (frame.joint == FrameInfo::kParticle)
  {
    if (!positions || frame.particle < 0 || frame.particle >= static_cast<int>(positions->size()))
      throw std::invalid_argument("frame '" + frame.name + "' is at its particle's position, which was not given");
    t.translation() = (*positions)[static_cast<size_t>(frame.particle)];
    if (frame.body >= 0)
    {
      if (!rotations || frame.body >= static_cast<int>(rotations->size()))
        throw std::invalid_argument("frame '" + frame.name + "' turns with its body, whose rotation was not given");
      t.linear() = (*rotations)[static_cast<size_t>(frame.body)];
    }
    return t;
  }
  // As KDL's joint pose: the origin's rotation O, then the motion along the axis given in the joint frame.
  const Eigen::Matrix3d origin = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(frame.rotation.data());
  t.translation() = toVector3(frame.origin);
  t.linear() = origin;
  const double value = jointValue(frame, q);
  if (frame.joint == FrameInfo::kPrismatic)
    t.translation() += origin * (value * toVector3(frame.axis));
  else if (frame.joint == FrameInfo::kRevolute)
    t.linear() = origin * Eigen::AngleAxisd(value, toVector3(frame.axis)).toRotationMatrix();
  return t;
}

std::vector<int> frameParents(const std::string& system, const std::vector<FrameInfo>& frames, int dof, int points,
                              bool planar)
{
  std::vector<int> parents;
  for (size_t i = 0; i < frames.size(); ++i)
  {
    const FrameInfo& f = frames[i];
    const auto fail = [&](const std::string& why)
    { throw std::invalid_argument(system + ": frame '" + f.name + "' " + why); };
    if (frameIndex(frames, f.name) != static_cast<int>(i))
      fail("is defined twice");
    const int parent = frameIndex(frames, f.parent);
    if (!f.parent.empty() && (parent < 0 || parent >= static_cast<int>(i)))
      fail("has parent '" + f.parent + "', which is not a frame defined before it");
    if (f.particle < -1 || f.particle >= points)
      fail("names point " + std::to_string(f.particle) + " of " + std::to_string(points));
    if (planar && f.origin[1] != 0.0)
      fail("has its origin off the plane y = 0");
    if (f.joint == FrameInfo::kParticle && (f.particle < 0 || !f.parent.empty()))
      fail("is at a particle's position, so it needs a particle and the root frame as its parent");
    if (f.joint != FrameInfo::kFixed && f.joint != FrameInfo::kParticle)
    {
      if (f.coordinate < 0 || f.coordinate >= dof)
        fail("is driven by coordinate " + std::to_string(f.coordinate) + " of " + std::to_string(dof));
      const Eigen::Vector3d a = toVector3(f.axis);
      if (std::abs(a.norm() - 1.0) > 1e-12)
        fail("has an axis that is not a unit vector");
      // In the plane: a slide along x-z, a turn about y, so that every frame keeps its y axis along world +-y.
      if (planar && (f.joint == FrameInfo::kPrismatic ? a.y() != 0.0 : (a.x() != 0.0 || a.z() != 0.0)))
        fail("has a joint axis that leaves the x-z plane");
    }
    parents.push_back(parent);
  }
  return parents;
}

std::vector<Eigen::Isometry3d> rootTransforms(const std::vector<FrameInfo>& frames, const std::vector<int>& parents,
                                              const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>* positions,
                                              const std::vector<Eigen::Matrix3d>* rotations)
{
  std::vector<Eigen::Isometry3d> out;
  out.reserve(frames.size());
  for (size_t i = 0; i < frames.size(); ++i)
  {
    const Eigen::Isometry3d local = jointTransform(frames[i], q, positions, rotations);
    out.push_back(parents[i] < 0 ? local : out[static_cast<size_t>(parents[i])] * local);
  }
  return out;
}

std::string limitViolations(const SystemDescription& description, const Eigen::VectorXd& q)
{
  std::ostringstream out;
  for (const FrameInfo& f : description.frames)
  {
    if (f.joint != FrameInfo::kRevolute && f.joint != FrameInfo::kPrismatic)
      continue;
    const double v = jointValue(f, q);
    const bool below = v<f.limits[0], above = v> f.limits[1];
    if (!below && !above)
      continue;
    const CoordinateInfo& c = description.coordinates[static_cast<std::size_t>(f.coordinate)];
    const bool own = f.multiplier == 1.0 && f.offset == 0.0;  // the coordinate's joint, or one that mimics it
    out << (out.tellp() > 0 ? ", " : "") << (own ? c.name : "the joint of " + f.name) << " = " << std::setprecision(4)
        << v << " " << c.unit << (below ? " below " : " above ") << (below ? f.limits[0] : f.limits[1]);
  }
  return out.str();
}

bool framesInPlane(const SystemDescription& description)
{
  for (const BodyInfo& b : description.bodies)
    if (b.spatial)
      return false;
  return true;
}

bool hasParticleFrames(const std::vector<FrameInfo>& frames)
{
  for (const FrameInfo& f : frames)
    if (f.joint == FrameInfo::kParticle)
      return true;
  return false;
}

}  // namespace lagrangian_sim
