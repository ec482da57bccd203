#include "lagrangian_sim/presentation/urdf_writer.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lagrangian_sim/presentation/kinematics.h"

namespace lagrangian_sim
{
namespace
{
// The shortest decimal that reads back as v (0.1, not 0.10000000000000001), without "-0".
std::string number(double v)
{
  for (int digits = 6;; ++digits)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << (v == 0.0 ? 0.0 : v);
    if (digits >= 17 || std::stod(s.str()) == v)
      return s.str();
  }
}

std::string triple(double a, double b, double c)
{
  return number(a) + " " + number(b) + " " + number(c);
}

std::string escaped(const std::string& text)  // for XML comments: "--" may not appear in them
{
  std::string out;
  for (char c : text)
    out += (c == '-' && !out.empty() && out.back() == '-') ? std::string(" -") : std::string(1, c);
  return out;
}

// URDF's fixed-axis roll, pitch and yaw of a rotation, R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& r)
{
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  if (std::abs(r(2, 0)) > 1.0 - 1e-12)  // gimbal lock: the yaw alone
    return Eigen::Vector3d(0.0, pitch, std::atan2(-r(0, 1), r(1, 1)));
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

// One <visual> of a rigid shape at `xyz` in its link, rotated by `rpy`.
void visual(std::ostream& out, const VisualInfo& v, const std::string& geometry, const Eigen::Vector3d& xyz,
            const Eigen::Vector3d& rpy)
{
  out << "    <visual name=\"" << v.name << "\">\n"
      << "      <origin xyz=\"" << triple(xyz.x(), xyz.y(), xyz.z()) << "\" rpy=\"" << triple(rpy.x(), rpy.y(), rpy.z())
      << "\"/>\n"
      << "      <geometry>" << geometry << "</geometry>\n"
      << "      <material name=\"" << v.name << "\"><color rgba=\"" << v.color[0] << " " << v.color[1] << " "
      << v.color[2] << " " << v.color[3] << "\"/></material>\n"
      << "    </visual>\n";
}

// The shapes of visuals that sit in frame `frame` (-1: the root) and keep their shape: boxes, spheres, wheels, and
// links to a child held by a fixed joint.
void linkVisuals(std::ostream& out, const std::vector<FrameInfo>& frames, const std::vector<VisualInfo>& visuals,
                 int frame)
{
  for (const VisualInfo& v : visuals)
  {
    if (frameIndex(frames, v.frame) != frame)
      continue;
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    switch (v.kind)
    {
      case VisualInfo::kBox:
        visual(out, v, "<box size=\"" + triple(v.size[0], v.size[1], v.size[2]) + "\"/>", zero, zero);
        break;
      case VisualInfo::kSphere:
        visual(out, v, "<sphere radius=\"" + number(v.size[0] / 2) + "\"/>", zero, zero);
        break;
      case VisualInfo::kAxialCylinder:
        visual(out, v, "<cylinder radius=\"" + number(v.size[0] / 2) + "\" length=\"" + number(v.size[2]) + "\"/>",
               zero, zero);
        break;
      case VisualInfo::kCylinder:  // a URDF cylinder's axis is z; the wheel's axle is y
        visual(out, v, "<cylinder radius=\"" + number(v.size[0] / 2) + "\" length=\"" + number(v.size[2]) + "\"/>",
               zero, Eigen::Vector3d(M_PI / 2, 0, 0));
        break;
      case VisualInfo::kLink:
      {
        const int to = frameIndex(frames, v.to_frame);
        if (to < 0 || frames[to].joint != FrameInfo::kFixed || frameIndex(frames, frames[to].parent) != frame)
          break;  // not rigid in this link
        const Eigen::Vector3d d = toVector3(frames[to].origin);
        // A cylinder from this link's origin to d: rotate z onto d (about y, since d lies in the x-z plane).
        visual(out, v, "<cylinder radius=\"" + number(v.size[0] / 2) + "\" length=\"" + number(d.norm()) + "\"/>",
               d / 2, Eigen::Vector3d(0, std::atan2(d.x(), d.z()), 0));
        break;
      }
      case VisualInfo::kSpring:
      case VisualInfo::kRope:
        break;  // they change shape: the markers draw them
    }
  }
}
}  // namespace

std::string robotDescription(const Model& model, const Presentation& presentation, const UrdfOptions& options)
{
  const SystemDescription& d = model.description();
  const std::vector<FrameInfo>& frames = d.frames;
  frameParents(d.name, frames, d.coordinateCount(), d.points(), framesInPlane(d));
  // A system file's particles move as any r_i(q, t), which no chain of one-coordinate joints reproduces: each hangs
  // from the root by a floating joint, at its initial position. robot_state_publisher skips floating joints, and the
  // node broadcasts those frames itself.
  const bool particles = hasParticleFrames(frames);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(d.default_position.data(),
                                                               static_cast<Eigen::Index>(d.default_position.size()));
  std::vector<Eigen::Vector3d> initial;
  std::vector<Eigen::Matrix3d> initial_rotations;
  std::vector<double> initial_angles;  // a planar body's, whose pitch -phi is written as it is
  const bool spatial = !d.bodies.empty() && d.bodies.front().spatial;
  if (particles)
  {
    initial = model.pointsInWorld(q0, 0.0);
    if (!d.bodies.empty())
      initial_rotations = model.bodyRotationsInWorld(q0, 0.0);
    if (!d.bodies.empty() && !spatial)
      initial_angles = model.bodyAngles(q0, 0.0);
  }
  const std::vector<VisualInfo> visuals = presentation.shapes(options.visual_density);
  const auto link = [&](int frame)
  {
    if (frame < 0)
      return options.root;
    return options.prefix.empty() ? std::string(frames[frame].name) : options.prefix + "/" + frames[frame].name;
  };

  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- " << d.name << ", written by `rosrun lagrangian_sim robot_description " << d.name
      << (particles ? ".yaml" : "") << "`\n     from its "
      << (particles ? std::string("system file")
                    : "definition (include/lagrangian_sim/built_in_systems/" + d.name + ".h)")
      << ". Do not edit.\n";
  for (const ParameterDescription& p : d.parameters)
    out << "     " << p.name << " = " << number(p.value) << " " << escaped(p.unit) << " (" << p.symbol << ")\n";
  for (const OptionDescription& o : d.options)
    out << "     " << o.name << " = " << o.value << "\n";
  out << "     visual_density = " << number(options.visual_density) << " kg/m^3\n";
  if (particles)
    out << "     Each particle (and rigid body) is a link on a floating joint from the root, placed at its initial\n"
        << "     position (a body turned by its angle): its r_i(q, t) is no chain of one-coordinate joints, so\n"
        << "     lagrangian_node broadcasts those frames on tf itself and robot_state_publisher, which skips\n"
        << "     floating joints, adds none. For rviz's RobotModel and other readers of links; rods between\n"
        << "     particles change length: markers draw them. -->\n";
  else
    out << "     Joints are named as the coordinates; feed robot_state_publisher the node's joint_states. Limits are\n"
        << "     the coordinates' domains, +-1e6 where there is none: the simulation does not use them. -->\n";
  out << "<robot name=\"" << d.name << "\">\n";
  out << "  <link name=\"" << options.root << "\">\n";
  linkVisuals(out, frames, visuals, -1);
  out << "  </link>\n";
  std::vector<bool> named(d.coordinates.size(), false);
  for (size_t i = 0; i < frames.size(); ++i)
  {
    const FrameInfo& f = frames[i];
    const int frame = static_cast<int>(i);
    out << "  <link name=\"" << link(frame) << "\">\n";
    linkVisuals(out, frames, visuals, frame);
    out << "  </link>\n";

    if (f.joint == FrameInfo::kParticle)
    {
      const Eigen::Isometry3d at = jointTransform(f, q0, &initial, &initial_rotations);  // where tf puts it
      const Eigen::Vector3d r = at.translation();
      // A planar body turned by phi about e_z (world -y): pitch -phi.
      const Eigen::Vector3d rpy = f.body < 0 ? Eigen::Vector3d::Zero()
                                  : spatial
                                      ? rollPitchYaw(at.linear())
                                      : Eigen::Vector3d(0.0, -initial_angles.at(static_cast<size_t>(f.body)), 0.0);
      out << "  <joint name=\"" << f.name << "_floating\" type=\"floating\">\n"
          << "    <parent link=\"" << link(-1) << "\"/>\n"
          << "    <child link=\"" << link(frame) << "\"/>\n"
          << "    <origin xyz=\"" << triple(r.x(), r.y(), r.z()) << "\" rpy=\"" << triple(rpy.x(), rpy.y(), rpy.z())
          << "\"/>\n"
          << "  </joint>\n";
      continue;
    }
    std::string joint = std::string(f.name) + "_joint", mimic;
    if (f.joint != FrameInfo::kFixed)
    {
      const std::string coordinate = d.coordinates[f.coordinate].name;
      if (!named[f.coordinate] && f.multiplier == 1.0 && f.offset == 0.0)
      {
        joint = coordinate;
        named[f.coordinate] = true;
      }
      else
        mimic = "    <mimic joint=\"" + coordinate + "\" multiplier=\"" + number(f.multiplier) + "\" offset=\"" +
                number(f.offset) + "\"/>\n";
    }
    const bool bounded = std::isfinite(f.limits[0]) || std::isfinite(f.limits[1]);
    const char* type = f.joint == FrameInfo::kFixed       ? "fixed"
                       : f.joint == FrameInfo::kPrismatic ? "prismatic"
                       : bounded                          ? "revolute"
                                                          : "continuous";
    const Eigen::Vector3d o =
        rollPitchYaw(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(f.rotation.data()));
    // Joint names stay unprefixed: they are the names in joint_states.
    out << "  <joint name=\"" << joint << "\" type=\"" << type << "\">\n"
        << "    <parent link=\"" << link(frameIndex(frames, f.parent)) << "\"/>\n"
        << "    <child link=\"" << link(frame) << "\"/>\n"
        << "    <origin xyz=\"" << triple(f.origin[0], f.origin[1], f.origin[2]) << "\" rpy=\""
        << triple(o.x(), o.y(), o.z()) << "\"/>\n";
    if (f.joint != FrameInfo::kFixed)
      out << "    <axis xyz=\"" << triple(f.axis[0], f.axis[1], f.axis[2]) << "\"/>\n";
    if (f.joint == FrameInfo::kPrismatic || bounded)
    {
      const auto limit = [](double v) { return std::isfinite(v) ? v : std::copysign(1e6, v); };
      out << "    <limit lower=\"" << number(limit(f.limits[0])) << "\" upper=\"" << number(limit(f.limits[1]))
          << "\" effort=\"1e6\" velocity=\"1e6\"/>\n";
    }
    out << mimic << "  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace lagrangian_sim
