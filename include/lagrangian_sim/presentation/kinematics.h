// Forward kinematics of a system's frames (FrameInfo): the transforms the node broadcasts on tf, computed joint by
// joint exactly as robot_state_publisher computes them from the URDF that robotDescription() (urdf_writer.h) writes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
/// A FrameInfo triple (an origin or an axis) as a vector.
inline Eigen::Vector3d toVector3(const std::array<double, 3>& a)
{
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

/// The index of the frame called `name` in `frames`, or -1 (also for an empty name: the root frame).
int frameIndex(const std::vector<FrameInfo>& frames, const std::string& name);

/// multiplier * q[coordinate] + offset (0 for a fixed joint), m or rad.
double jointValue(const FrameInfo& frame, const Eigen::VectorXd& q);

/// The frame in its parent at q: the joint origin (its translation and rotation), then the joint's slide or turn; a
/// kParticle frame at its point's position in `positions` (the model's pointsInWorld(q, t); std::invalid_argument
/// without them). A rigid body's frame (FrameInfo::body) is turned by its rotation in `rotations`
/// (Model::bodyRotationsInWorld).
Eigen::Isometry3d jointTransform(const FrameInfo& frame, const Eigen::VectorXd& q,
                                 const std::vector<Eigen::Vector3d>* positions = nullptr,
                                 const std::vector<Eigen::Matrix3d>* rotations = nullptr);

/// The index of each frame's parent, -1 for the root frame. Throws std::invalid_argument naming the frame if its
/// parent is unknown or listed after it, if a name repeats, or, with `planar`, if its joint does not fit the plane
/// (see FrameInfo). `points`: the particles and bodies' centres (SystemDescription::points) a kParticle frame may
/// name.
std::vector<int> frameParents(const std::string& system, const std::vector<FrameInfo>& frames, int dof, int points,
                              bool planar = true);

/// The joints whose values at q are outside their limits (FrameInfo::limits: a URDF's <limit>, which the simulation
/// reports and does not enforce), as "shoulder_pan = 3.2 rad above 2.9, ...", or empty.
std::string limitViolations(const SystemDescription& description, const Eigen::VectorXd& q);

/// Whether a system's frames keep the notes' plane: it has no body in space (a robot's links are).
bool framesInPlane(const SystemDescription& description);

/// Every frame in the root frame at q; `parents` from frameParents.
std::vector<Eigen::Isometry3d> rootTransforms(const std::vector<FrameInfo>& frames, const std::vector<int>& parents,
                                              const Eigen::VectorXd& q,
                                              const std::vector<Eigen::Vector3d>* positions = nullptr,
                                              const std::vector<Eigen::Matrix3d>* rotations = nullptr);
/// Whether any frame is a kParticle one (so that its transforms need the particles' positions).
bool hasParticleFrames(const std::vector<FrameInfo>& frames);

}  // namespace lagrangian_sim
