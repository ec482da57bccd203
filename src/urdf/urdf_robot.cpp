#include "lagrangian_sim/urdf/urdf_robot.h"

#include "lagrangian_sim/model/inertia.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

namespace lagrangian_sim
{
namespace
{
using Vector = std::array<double, 3>;
using Matrix = std::array<double, 9>;  // row-major

Matrix product(const Matrix& a, const Matrix& b)
{
  Matrix out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        out[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return out;
}
Vector rotate(const Matrix& r, const Vector& v)
{
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}
Matrix rotation(const urdf::Rotation& q)
{
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
          2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
          2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}
Vector vector(const urdf::Vector3& v)
{
  return {v.x, v.y, v.z};
}

// A pose in a body's frame: its axes and origin there.
struct Pose
{
  Matrix rotation{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  Vector translation{{0.0, 0.0, 0.0}};
  Pose then(const urdf::Pose& p) const
  {
    const Vector t = rotate(rotation, vector(p.position));
    return {product(rotation, lagrangian_sim::rotation(p.rotation)),
            {t[0] + translation[0], t[1] + translation[1], t[2] + translation[2]}};
  }
};

// A body's mass, first moment and inertia about its frame's origin (its axes), summed over the links fixed to it.
struct MassProperties
{
  bool given = false;
  double mass = 0.0;
  Vector first{{0.0, 0.0, 0.0}};
  Matrix second{};

  void add(const urdf::Inertial& in, const Pose& link)
  {
    given = true;
    const Pose at = link.then(in.origin);
    const Matrix& r = at.rotation;
    const Matrix tensor{in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz};
    Matrix rt;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        rt[3 * i + j] = r[3 * j + i];
    const Matrix turned = product(product(r, tensor), rt);
    const Vector& c = at.translation;
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int i = 0; i < 3; ++i)
    {
      first[i] += in.mass * c[i];
      for (int j = 0; j < 3; ++j)
        second[3 * i + j] += turned[3 * i + j] + in.mass * ((i == j ? cc : 0.0) - c[i] * c[j]);
    }
    mass += in.mass;
  }
  // The centre of mass and the inertia about it, into the tree link.
  void into(TreeLink& l) const
  {
    l.mass = mass;
    Vector c{0.0, 0.0, 0.0};
    if (mass > 0.0)
      c = {first[0] / mass, first[1] / mass, first[2] / mass};
    l.center = c;
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    Matrix i;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        i[3 * a + b] = second[3 * a + b] - mass * ((a == b ? cc : 0.0) - c[a] * c[b]);
    l.inertia = {i[0], i[4], i[8], i[1], i[2], i[5]};
  }
};

const char* typeName(int type)
{
  switch (type)
  {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// urdfdom's own messages (it returns null on an error and says why through console_bridge), gathered.
class Messages final : public console_bridge::OutputHandler
{
public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override
  {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

private:
  std::string text_;
};

// The joints that make a cycle, named ("joints 'a', 'b' make a cycle (l1 <- l2 <- l1)"), or empty. Read with
// TinyXML2, the XML library ROS's urdf uses: only the joints' parent and child links.
std::string cycleOf(const std::string& xml)
{
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS || !document.RootElement())
    return "";
  std::map<std::string, std::pair<std::string, std::string>> parent;  // child link -> (parent link, joint)
  for (const tinyxml2::XMLElement* j = document.RootElement()->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint"))
  {
    const tinyxml2::XMLElement* p = j->FirstChildElement("parent");
    const tinyxml2::XMLElement* c = j->FirstChildElement("child");
    if (p && c && p->Attribute("link") && c->Attribute("link") && j->Attribute("name"))
      parent[c->Attribute("link")] = {p->Attribute("link"), j->Attribute("name")};
  }
  for (const auto& start : parent)
  {
    // Up from `start` through the parents: a link seen twice closes a cycle.
    std::vector<std::string> path{start.first};
    for (auto up = parent.find(start.first); up != parent.end(); up = parent.find(up->second.first))
    {
      const std::size_t seen =
          static_cast<std::size_t>(std::find(path.begin(), path.end(), up->second.first) - path.begin());
      path.push_back(up->second.first);
      if (seen + 1 == path.size())
        continue;
      std::string joints, links;
      for (std::size_t l = seen; l < path.size(); ++l)
      {
        links += (links.empty() ? "" : " <- ") + path[l];
        if (l + 1 < path.size())
          joints += (joints.empty() ? "'" : ", '") + parent.at(path[l]).second + "'";
      }
      return "joints " + joints + " make a cycle (" + links + "): a URDF is a tree";
    }
  }
  return "";
}

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, const std::string& source)
{
  // Before urdfdom, which names no element of a cycle and leaks its links' shared pointers on one.
  if (const std::string cycle = cycleOf(xml); !cycle.empty())
    throw std::invalid_argument(source + ": not a URDF: " + cycle);
  static std::mutex mutex;  // console_bridge's handler is one for the process
  const std::lock_guard<std::mutex> lock(mutex);
  Messages messages;
  console_bridge::useOutputHandler(&messages);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw std::invalid_argument(source + ": not a URDF: " +
                                (messages.text().empty() ? std::string("urdfdom could not read it") : messages.text()));
  return model;
}

class TreeBuilder
{
public:
  TreeBuilder(const urdf::ModelInterface& model, const std::string& source) : model_(model), source_(source) {}

  UrdfRobot build()
  {
    const urdf::LinkConstSharedPtr root = model_.getRoot();
    if (!root)
      throw std::invalid_argument(source_ + ": the URDF has no root link");
    robot_.root = root->name;
    robot_.tree.name = model_.getName();
    visit(*root, -1, Pose{});
    if (robot_.tree.links.empty())
      throw std::invalid_argument(source_ + ": robot '" + model_.getName() +
                                  "' has no movable joint (revolute, continuous or prismatic)");
    resolveMimics();
    for (std::size_t i = 0; i < robot_.tree.links.size(); ++i)
    {
      TreeLink& l = robot_.tree.links[i];
      if (!bodies_[i].given)
        throw std::invalid_argument(source_ + ": link '" + l.name + "' moves (joint '" + l.joint +
                                    "') but has no <inertial>, nor any link fixed to it: it would have no mass");
      bodies_[i].into(l);
      const std::string violation = inertiaViolation(l.inertia);
      if (!violation.empty() && inertiaIndefiniteness(l.inertia).empty())
        robot_.warnings.push_back(source_ + ": link '" + l.name + "' (with the links fixed to it): " + violation +
                                  "; it is simulated as given, as KDL and Gazebo take it");
    }
    try
    {
      robot_.tree.validate();
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(source_ + ": " + e.what());
    }
    return std::move(robot_);
  }

private:
  // Each <mimic> joint's leader by name, as a tree link: a movable joint that mimics none. A mimic of a mimic follows
  // the first leader up the chain, the multipliers and offsets composed (q = a (a' q_0 + b') + b); a chain that comes
  // back to itself is refused, naming its joints.
  void resolveMimics()
  {
    const auto index = [&](const std::string& name)
    {
      return std::find_if(robot_.joints.begin(), robot_.joints.end(),
                          [&](const UrdfJoint& k) { return k.name == name; }) -
             robot_.joints.begin();
    };
    std::vector<UrdfJoint> resolved = robot_.joints;
    for (std::size_t i = 0; i < robot_.joints.size(); ++i)
    {
      UrdfJoint& j = resolved[i];
      if (j.mimics.empty())
        continue;
      std::string chain = "'" + j.name + "'";
      for (auto leader = index(j.mimics);; leader = index(robot_.joints[leader].mimics))
      {
        if (leader == static_cast<long>(robot_.joints.size()))
          throw std::invalid_argument(source_ + ": joint '" + j.name + "' (" + j.type + ") mimics joint '" +
                                      robot_.joints[i].mimics +
                                      "', which is no movable joint with a value of its own (a fixed joint, or "
                                      "none)" +
                                      (chain.find(',') == std::string::npos ? "" : " at the end of " + chain));
        const UrdfJoint& l = robot_.joints[leader];
        if (static_cast<std::size_t>(leader) == i || chain.find("'" + l.name + "'") != std::string::npos)
          throw std::invalid_argument(source_ + ": joints " + chain + ", '" + l.name +
                                      "' mimic each other in a cycle: none has a value of its own");
        chain += ", '" + l.name + "'";
        if (l.mimics.empty())
        {
          j.mimics = l.name;
          robot_.tree.links[i].mimic = static_cast<int>(leader);
          break;
        }
        j.offset += j.multiplier * l.offset;
        j.multiplier *= l.multiplier;
      }
      robot_.tree.links[i].multiplier = j.multiplier;
      robot_.tree.links[i].offset = j.offset;
    }
    robot_.joints = std::move(resolved);
  }

  // Link `link`, fixed to tree link `body` (-1: the root) at `pose` and attached by `joint` (null for the root), and
  // what hangs from it.
  void visit(const urdf::Link& link, int body, const Pose& pose, const urdf::Joint* joint = nullptr)
  {
    UrdfLinkFrame frame;
    frame.name = link.name;
    frame.body = body;
    frame.translation = pose.translation;
    frame.rotation = pose.rotation;
    if (joint)
    {
      frame.parent = joint->parent_link_name;
      frame.joint = joint->name;
      frame.coordinate = joint->type == urdf::Joint::FIXED ? -1 : body;
      const Pose origin = Pose{}.then(joint->parent_to_joint_origin_transform);
      frame.origin_translation = origin.translation;
      frame.origin_rotation = origin.rotation;
    }
    robot_.frames.push_back(frame);
    if (link.inertial && body >= 0)
      bodies_[body].add(*link.inertial, pose);
    for (const urdf::JointSharedPtr& joint : link.child_joints)
    {
      const urdf::LinkConstSharedPtr child = model_.getLink(joint->child_link_name);
      if (!child)
        throw std::invalid_argument(source_ + ": joint '" + joint->name + "' has no child link '" +
                                    joint->child_link_name + "'");
      const Pose at = pose.then(joint->parent_to_joint_origin_transform);
      if (joint->type == urdf::Joint::FIXED)
      {
        visit(*child, body, at, joint.get());
        continue;
      }
      visit(*child, addJoint(*joint, body, at), Pose{}, joint.get());
    }
  }
  // A movable joint as a tree link (the child's body) from `body`, its frame at `at` there; the link's index.
  int addJoint(const urdf::Joint& joint, int body, const Pose& at)
  {
    const std::string what = source_ + ": joint '" + joint.name + "' (" + typeName(joint.type) + ")";
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS &&
        joint.type != urdf::Joint::PRISMATIC)
      throw std::invalid_argument(what +
                                  ": only revolute, continuous, prismatic and fixed joints are supported (a "
                                  "floating or planar base is not yet)");
    const Vector axis = vector(joint.axis);
    const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    if (!(norm > 0.0) || !std::isfinite(norm))
      throw std::invalid_argument(what + ": its axis must not be zero");
    TreeLink l;
    l.name = joint.child_link_name;
    l.joint = joint.name;
    l.parent = body;
    l.type = joint.type == urdf::Joint::PRISMATIC ? TreeLink::Joint::kPrismatic : TreeLink::Joint::kRevolute;
    l.origin_translation = at.translation;
    l.origin_rotation = at.rotation;
    l.axis = {axis[0] / norm, axis[1] / norm, axis[2] / norm};
    robot_.tree.links.push_back(l);
    bodies_.emplace_back();
    UrdfJoint info;
    info.name = joint.name;
    info.type = typeName(joint.type);
    if (joint.type != urdf::Joint::CONTINUOUS && joint.limits)
    {
      info.limited = true;
      info.lower = joint.limits->lower;
      info.upper = joint.limits->upper;
    }
    if (joint.limits)
    {
      info.effort = joint.limits->effort;
      info.velocity = joint.limits->velocity;
    }
    if (joint.dynamics)
    {
      info.damping = robot_.tree.links.back().damping = joint.dynamics->damping;
      info.friction = joint.dynamics->friction;
    }
    if (joint.mimic)
    {
      info.mimics = joint.mimic->joint_name;
      info.multiplier = robot_.tree.links.back().multiplier = joint.mimic->multiplier;
      info.offset = robot_.tree.links.back().offset = joint.mimic->offset;
    }
    robot_.joints.push_back(info);
    return static_cast<int>(robot_.tree.links.size()) - 1;
  }

  const urdf::ModelInterface& model_;
  const std::string& source_;
  UrdfRobot robot_;
  std::vector<MassProperties> bodies_;
};
}  // namespace

UrdfRobot readUrdf(const std::string& xml, const std::string& source)
{
  const urdf::ModelInterfaceSharedPtr model = parse(xml, source);
  return TreeBuilder(*model, source).build();
}

UrdfRobot readUrdfFile(const std::string& path)
{
  errno = 0;
  std::ifstream in(path);
  if (!in)  // why, as open(2) said: no such file, permission denied
    throw std::invalid_argument(path + ": cannot be read" + (errno ? std::string(": ") + std::strerror(errno) : ""));
  std::ostringstream text;
  text << in.rdbuf();
  return readUrdf(text.str(), path);
}

}  // namespace lagrangian_sim
