// A robot's URDF as a kinematic tree (kinematic_tree.h), the front end of issue 36: read with urdfdom (the parser
// ROS's own urdf package wraps), each movable joint (revolute, continuous, prismatic) a coordinate along its axis from
// its origin (a <mimic> joint instead following its leader's, the constraint eliminated; its <dynamics damping> the
// generalised force -b q', its friction read but not modelled) and the link it
// moves a rigid body with the link's <inertial>, every fixed joint merged into its parent
// (the child's inertia added to the body it is fixed to, its frame kept for tf), as kdl_parser and
// robot_state_publisher read a URDF. The root link does not move: its inertia is ignored, as KDL ignores it.
// Gravity is 9.81 m/s^2 along the root's -z. Plain C++ over urdfdom (no ROS header).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "lagrangian_sim/model/kinematic_tree.h"

namespace lagrangian_sim
{
/// A movable joint's data besides its kinematics: its limits (revolute and prismatic joints), and its <dynamics>.
struct UrdfJoint
{
  std::string name;
  std::string type;                 ///< "revolute", "continuous" or "prismatic"
  bool limited = false;             ///< revolute and prismatic joints have limits; continuous ones none
  double lower = 0.0, upper = 0.0;  ///< rad or m
  double effort = 0.0, velocity = 0.0;
  double damping = 0.0;   ///< N m s/rad or N s/m: the generalised force -damping q' (the tree link's damping)
  double friction = 0.0;  ///< Coulomb friction: read, not modelled
  /// A <mimic> joint's leader (empty: none), and its value multiplier * q_leader + offset (the tree link's mimic); a
  /// mimic of a mimic has the first joint up its chain with a value of its own as its leader, the values composed.
  std::string mimics;
  double multiplier = 1.0, offset = 0.0;
};

/// Where a URDF link is: fixed to tree link `body` (-1: the root, which does not move), at `translation` and
/// `rotation` (row-major) in that body's frame; and, as robot_state_publisher has it, attached to its URDF parent
/// link by its joint, whose origin is in the parent link's frame.
struct UrdfLinkFrame
{
  std::string name;
  int body = -1;
  std::array<double, 3> translation{{0.0, 0.0, 0.0}};
  std::array<double, 9> rotation{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  std::string parent;   ///< the parent link (empty for the root)
  std::string joint;    ///< the joint from it (empty for the root)
  int coordinate = -1;  ///< the tree link (and coordinate) the joint moves; -1 for a fixed joint
  std::array<double, 3> origin_translation{{0.0, 0.0, 0.0}};  ///< the joint's origin in the parent link's frame
  std::array<double, 9> origin_rotation{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
};

struct UrdfRobot
{
  KinematicTree tree;                 ///< a link per movable joint, named as the URDF's child link and joint
  std::vector<UrdfJoint> joints;      ///< per tree link (a mimic joint's too), in the tree's order
  std::vector<UrdfLinkFrame> frames;  ///< every URDF link, the root first
  std::string root;                   ///< the root link's name
  /// What the URDF has that no body could have but the dynamics takes (an inertia breaking the triangle inequality,
  /// as CAD exports round them), each naming the link: simulated as given, as KDL and Gazebo do.
  std::vector<std::string> warnings;
};

/// The robot of the URDF text `xml` (`source` names it in messages); a <mimic> joint a tree link that follows its
/// leader's coordinate. Throws std::invalid_argument naming the element: a text urdfdom cannot read (with its own
/// message, or the joints of a cycle), a floating or planar joint, mimics that lead to no movable joint with a value of
/// its own (none, a fixed joint, or a cycle of mimics), an axis of zero length, an inertia that is not positive
/// semidefinite, a moving link with no mass or inertia on it or fixed to it, no movable joint.
UrdfRobot readUrdf(const std::string& xml, const std::string& source);
/// The same from a file.
UrdfRobot readUrdfFile(const std::string& path);

}  // namespace lagrangian_sim
