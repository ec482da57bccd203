// Forward kinematics of a system's frames (FrameInfo): the transforms the node broadcasts on tf, computed joint by
// joint exactly as robot_state_publisher computes them from the URDF that robotDescription() writes.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lagrangian_sim/model.h"

namespace lagrangian_sim
{
/// The index of the frame called `name` in `frames`, or -1 (also for a null name: the root frame).
int frameIndex(const std::vector<FrameInfo>& frames, const char* name);

/// multiplier * q[coordinate] + offset (0 for a fixed joint), m or rad.
double jointValue(const FrameInfo& frame, const Eigen::VectorXd& q);

/// The frame in its parent at q: the joint origin, then the joint's slide or turn.
Eigen::Isometry3d jointTransform(const FrameInfo& frame, const Eigen::VectorXd& q);

/// The index of each frame's parent, -1 for the root frame. Throws std::invalid_argument naming the frame if its
/// parent is unknown or listed after it, if a name repeats, or if its joint does not fit the plane (see FrameInfo).
std::vector<int> frameParents(const std::string& system, const std::vector<FrameInfo>& frames, int dof, int particles);

/// Every frame in the root frame at q; `parents` from frameParents.
std::vector<Eigen::Isometry3d> rootTransforms(const std::vector<FrameInfo>& frames, const std::vector<int>& parents,
                                              const Eigen::VectorXd& q);

/// Names and placement of the generated URDF.
struct UrdfOptions
{
  std::string root = "world";      ///< the root link: the node's frame_id
  std::string prefix;              ///< prepended with '/' to every other link (the node's tf_prefix)
  double visual_density = 1000.0;  ///< kg/m^3, as the node's ~visual_density: sizes the bodies' shapes
};

/// A URDF of the system: one link per frame, with the joints of FrameInfo named as the coordinates (prismatic, or
/// continuous for an unbounded angle; URDF's revolute joints must have limits) and the rigid shapes of visuals() as
/// link visuals. A spring or rope changes shape as the system moves, which a URDF cannot describe: the markers draw
/// those. robot_state_publisher fed with the node's joint_states then gives the node's frames.
std::string robotDescription(const Model& model, const UrdfOptions& options);

}  // namespace lagrangian_sim
