// A robot's URDF (urdf_robot.h) in the intermediate form of the system files (SystemFile with a kinematic tree), so
// that the node, the tools, the printed equations and live reconfiguration take a robot as any tree file: its
// coordinates the movable joints (named as them, their limits one-sided constraints unless asked otherwise), its
// bodies the moving links, its tf frames the URDF's links as robot_state_publisher publishes them, and its physical
// parameters gravity and each joint's damping.
#pragma once

#include <string>

#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/urdf/urdf_robot.h"

namespace lagrangian_sim
{
/// The name of the parameter holding joint `joint`'s damping: "<joint>_damping", with any character a ROS name may
/// not hold replaced by '_'.
std::string dampingParameterName(const std::string& joint);

/// The robot as a tree file: its parameters `gravity` (g, m/s^2 along the root link's -z, 9.81 by default; at least
/// 0) and `<joint>_damping` for each joint (b, N m s/rad or N s/m, its <dynamics damping> by default; at least 0),
/// at rest with every joint at 0 (or at the nearest limit where 0 is outside it). With joint_limits, each limited
/// joint's limits are the one-sided constraints "<joint>_lower" (q - lower >= 0) and "<joint>_upper" (upper - q >= 0),
/// all with the restitution of the parameter `joint_limit_restitution` (e, 0 by default: the joint stops dead; 0 to
/// 1), a mimic joint's left to its leader's; without, they are only reported. `source` names it in messages. Throws
/// std::invalid_argument naming the joint whose parameter name another joint's takes.
SystemFile urdfSystemFile(const UrdfRobot& robot, const std::string& source, bool joint_limits = true);

/// Whether a path names a URDF (it ends in .urdf).
bool isUrdfPath(const std::string& path);

/// The URDF in `path` (a path or package:// URL) read (readUrdf) and made a tree file (urdfSystemFile).
SystemFile readUrdfSystemFile(const std::string& path, bool joint_limits = true);

}  // namespace lagrangian_sim
