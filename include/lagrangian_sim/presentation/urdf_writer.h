// The URDF of a system, from its frames (FrameInfo) and visuals: what robot_state_publisher and rviz's RobotModel
// read. The node's own tf comes from the same frames through kinematics.h.
#pragma once

#include <string>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/presentation/presentation.h"

namespace lagrangian_sim
{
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
/// those. robot_state_publisher fed with the node's joint_states then gives the node's frames. A system file's
/// particles (FrameInfo::kParticle) hang from the root by floating joints at their initial positions, which
/// robot_state_publisher skips: the node broadcasts those frames itself.
std::string robotDescription(const Model& model, const Presentation& presentation, const UrdfOptions& options);

}  // namespace lagrangian_sim
