#include "lagrangian_sim/symbolic/urdf_system_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
using GiNaC::ex;

// The larger a URDF read may be than a system file: a robot's description with many links, not its meshes.
constexpr std::size_t kMaxUrdfSize = 16 << 20;

std::string number(double v)
{
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

// What a coordinate's description says of its joint: its type, link, limits and ratings as the URDF gives them.
std::string jointDescription(const UrdfJoint& joint, const TreeLink& link, bool enforced)
{
  const bool prismatic = joint.type == "prismatic";
  const std::string unit = prismatic ? " m" : " rad";
  std::string text = joint.type + " joint moving link '" + link.name + "'";
  if (joint.limited)
    text += "; limits [" + number(joint.lower) + ", " + number(joint.upper) + "]" + unit +
            (enforced ? " (one-sided constraints)" : " (reported, not enforced)");
  if (joint.effort > 0.0)
    text += "; effort " + number(joint.effort) + (prismatic ? " N" : " N m");
  if (joint.velocity > 0.0)
    text += "; velocity " + number(joint.velocity) + unit + "/s";
  if (joint.friction != 0.0)
    text += "; friction " + number(joint.friction) + " (not modelled)";
  return text;
}

// A mimic joint as its leader's description says it.
std::string mimicDescription(const UrdfJoint& joint)
{
  return "; joint '" + joint.name + "' mimics it: " + number(joint.multiplier) + " " + joint.mimics +
         (joint.offset == 0.0 ? std::string() : " + " + number(joint.offset));
}

// v as the exact rational of its shortest decimal form (0.02 as 1/50, not the double's 5764607523034235/2^58): the
// same double again when evaluated, so the tree's programs see the URDF's numbers unchanged, and a derivation printed
// from it reads as the URDF does.
GiNaC::numeric decimalValue(double v)
{
  if (v == 0.0 || !std::isfinite(v))
    return exactValue(v);
  for (int digits = 1; digits <= 17; ++digits)
  {
    std::ostringstream out;
    out << std::scientific << std::setprecision(digits - 1) << v;
    if (std::stod(out.str()) != v)
      continue;
    const std::string text = out.str();  // [-]d.ddde[+-]xx
    const std::size_t e = text.find('e');
    std::string mantissa = text.substr(0, e);
    mantissa.erase(std::remove(mantissa.begin(), mantissa.end(), '.'), mantissa.end());
    const int exponent = std::stoi(text.substr(e + 1)) - (digits - 1);
    const GiNaC::numeric m(mantissa.c_str()), scale = GiNaC::numeric(10).power(std::abs(exponent));
    return exponent >= 0 ? m * scale : m / scale;
  }
  return exactValue(v);
}

// A tree link's numbers as exact expressions (so that the tree's programs see the URDF's doubles unchanged).
BasicTreeLink<ex> exactLink(const TreeLink& l)
{
  BasicTreeLink<ex> out;
  out.name = l.name;
  out.joint = l.joint;
  out.parent = l.parent;
  out.type =
      l.type == TreeLink::Joint::kRevolute ? BasicTreeLink<ex>::Joint::kRevolute : BasicTreeLink<ex>::Joint::kPrismatic;
  out.axis = l.axis;
  for (int k = 0; k < 3; ++k)
  {
    out.origin_translation[k] = decimalValue(l.origin_translation[k]);
    out.center[k] = decimalValue(l.center[k]);
  }
  for (int k = 0; k < 9; ++k)
    out.origin_rotation[k] = decimalValue(l.origin_rotation[k]);
  for (int k = 0; k < 6; ++k)
    out.inertia[k] = decimalValue(l.inertia[k]);
  out.mass = decimalValue(l.mass);
  out.mimic = l.mimic;
  out.multiplier = l.multiplier;
  out.offset = l.offset;
  return out;
}

class UrdfFileBuilder
{
public:
  UrdfFileBuilder(const UrdfRobot& robot, const std::string& source, bool joint_limits)
      : robot_(robot), joint_limits_(joint_limits)
  {
    f_.source = source;
    f_.derived = false;  // deriveTreeFile, when asked: the model needs only the recursions
  }

  SystemFile build()
  {
    SymbolicDerivation& d = f_.derivation;
    d.system = robot_.tree.name;
    d.title = "Robot '" + robot_.tree.name + "' from its URDF";
    d.dimension = 3;
    f_.description =
        d.title + ": " + std::to_string(robot_.tree.links.size()) + " movable joints, root link '" + robot_.root + "'";
    addParameter("gravity", "g", "m/s^2", 9.81, "gravitational acceleration along the root link's -z");
    f_.tree.name = robot_.tree.name;
    f_.tree.gravity = {ex(0), ex(0), -ex(d.parameters.front())};
    coordinate_ = robot_.tree.coordinateOf();
    for (std::size_t j = 0; j < robot_.tree.links.size(); ++j)
      addJoint(j);
    if (joint_limits_)
      addJointLimits();
    // n = 6B - K_H: each joint leaves one of a body's six freedoms, and each mimic takes its own.
    d.holonomic_constraints = static_cast<int>(6 * robot_.tree.links.size()) - static_cast<int>(f_.coordinates.size());
    addFrames();
    return std::move(f_);
  }

private:
  void addParameter(const std::string& name, const std::string& symbol, const std::string& unit, double value,
                    const std::string& description)
  {
    if (const auto [at, inserted] = names_.emplace(name, description); !inserted)
      throw std::invalid_argument(f_.source + ": " + description + " would be parameter '" + name +
                                  "', which is already " + at->second);
    SymbolicDerivation& d = f_.derivation;
    d.parameters.push_back(detail::makeSymbol(symbol));
    d.parameter_units.push_back(unit);
    d.parameter_names.push_back(name);
    f_.parameter_values.push_back(value);
    f_.parameters.push_back({name, symbol, unit, value, ParameterDomain::kNonNegative, description, value});
    f_.parameter_mins.push_back(0.0);
  }

  void addJoint(std::size_t j)
  {
    const TreeLink& link = robot_.tree.links[j];
    const UrdfJoint& joint = robot_.joints[j];
    SymbolicDerivation& d = f_.derivation;
    const bool revolute = link.type == TreeLink::Joint::kRevolute;
    if (link.mimic >= 0)
    {
      CoordinateInfo& leader = f_.coordinates[static_cast<std::size_t>(coordinate_[j])];
      leader.description += mimicDescription(joint);
      f_.following_joints.push_back({link.joint, coordinate_[j], link.multiplier, link.offset});
    }
    else
    {
      f_.coordinates.push_back({link.joint, revolute ? "rad" : "m", jointDescription(joint, link, joint_limits_)});
      f_.domains.push_back({-INFINITY, INFINITY});  // the limits, where kept, are one-sided constraints
      d.q.push_back(detail::makeSymbol(link.joint));
      d.qd.push_back(detail::makeSymbol(link.joint + "_dot"));
      d.qdd.push_back(detail::makeSymbol(link.joint + "_ddot"));
      // At rest at 0, or at the limit nearest it.
      f_.initial_position.push_back(joint.limited ? std::min(std::max(0.0, joint.lower), joint.upper) : 0.0);
      f_.initial_velocity.push_back(0.0);
    }

    addParameter(dampingParameterName(link.joint), "b_" + link.joint, revolute ? "N m s/rad" : "N s/m", link.damping,
                 "the viscous damping of joint '" + link.joint + "' (<dynamics damping>)");
    BasicTreeLink<ex> exact = exactLink(link);
    exact.damping = d.parameters.back();
    f_.tree.links.push_back(exact);
    f_.masses.push_back(exact.mass);
    BodyInfo body{link.name, "link '" + link.name + "', moved by joint '" + link.joint + "'", BodyInfo::kNone};
    body.spatial = true;
    f_.bodies.push_back(body);
    f_.body_sizes.push_back({ex(0), ex(0), ex(0)});
    // Drawn as a rod from its parent's frame (or the root link's) to its own.
    f_.links.push_back({link.parent < 0 ? robot_.root : robot_.tree.links[link.parent].name, link.name});
  }

  // Each limited joint's limits as one-sided constraints q - lower >= 0 and upper - q >= 0, met with the restitution
  // e of the parameter joint_limit_restitution. A mimic joint's limits are its leader's business: the URDF's
  // followers repeat them, and two rows for one coordinate at once would make the contacts' forces undetermined.
  void addJointLimits()
  {
    SymbolicDerivation& d = f_.derivation;
    ex restitution;
    bool added = false;
    for (std::size_t j = 0; j < robot_.tree.links.size(); ++j)
    {
      const UrdfJoint& joint = robot_.joints[j];
      if (!joint.limited || robot_.tree.links[j].mimic >= 0)
        continue;
      if (!added)
      {
        added = true;
        addParameter("joint_limit_restitution", "e_limit", "", 0.0,
                     "the coefficient of restitution of every joint limit (0: the joint stops dead; at most 1)");
        restitution = d.parameters.back();
      }
      const ex q = d.q[static_cast<std::size_t>(coordinate_[j])];
      const std::string unit = robot_.tree.links[j].type == TreeLink::Joint::kRevolute ? " rad" : " m";
      for (const bool lower : {true, false})
      {
        d.unilateral_names.push_back(robot_.tree.links[j].joint + (lower ? "_lower" : "_upper"));
        d.unilateral_constraints.push_back(lower ? q - joint.lower : joint.upper - q);
        d.restitutions.push_back(restitution);
        d.unilateral_force_directions.emplace_back();  // |grad f| = 1: the force is the joint's torque or force
        f_.unilateral_force_descriptions.push_back(std::string("the limit's ") +
                                                   (unit == " rad" ? "torque, N m" : "force, N") +
                                                   " on the joint (positive pushing it back inside)");
        f_.unilateral_descriptions.push_back("joint '" + robot_.tree.links[j].joint + "' at its " +
                                             (lower ? "lower" : "upper") + " limit " +
                                             number(lower ? joint.lower : joint.upper) + unit);
      }
    }
  }

  // Every URDF link a frame, attached to its URDF parent by its joint, as robot_state_publisher publishes them; the
  // root link at the node's frame_id.
  void addFrames()
  {
    for (const UrdfLinkFrame& l : robot_.frames)
    {
      FrameInfo frame{l.name, l.parent, -1, FrameInfo::kFixed, -1, l.origin_translation, {{0.0, 0.0, 1.0}}};
      frame.rotation = l.origin_rotation;
      if (l.coordinate >= 0)
      {
        const TreeLink& link = robot_.tree.links[static_cast<std::size_t>(l.coordinate)];
        const UrdfJoint& joint = robot_.joints[static_cast<std::size_t>(l.coordinate)];
        frame.joint = link.type == TreeLink::Joint::kRevolute ? FrameInfo::kRevolute : FrameInfo::kPrismatic;
        frame.coordinate = coordinate_[static_cast<std::size_t>(l.coordinate)];
        frame.multiplier = link.multiplier;
        frame.offset = link.offset;
        frame.axis = link.axis;
        if (joint.limited)
          frame.limits = {joint.lower, joint.upper};
      }
      f_.frames.push_back(frame);
    }
  }

  const UrdfRobot& robot_;
  const bool joint_limits_;
  SystemFile f_;
  std::vector<int> coordinate_;               ///< each tree link's coordinate (its leader's for a mimic)
  std::map<std::string, std::string> names_;  ///< parameter names taken, and by what
};
}  // namespace

std::string dampingParameterName(const std::string& joint)
{
  std::string name = joint + "_damping";
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      c = '_';
  if (!std::isalpha(static_cast<unsigned char>(name.front())))
    name = "joint_" + name;
  return name;
}

SystemFile urdfSystemFile(const UrdfRobot& robot, const std::string& source, bool joint_limits)
{
  SystemFile file = UrdfFileBuilder(robot, source, joint_limits).build();
  file.warnings = robot.warnings;
  return file;
}

bool isUrdfPath(const std::string& path)
{
  const std::string suffix = ".urdf";
  return path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

SystemFile readUrdfSystemFile(const std::string& path, bool joint_limits)
{
  return urdfSystemFile(readUrdf(readFileText(path, kMaxUrdfSize, "a URDF"), path), path, joint_limits);
}

}  // namespace lagrangian_sim
