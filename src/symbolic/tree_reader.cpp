// A system file's kinematic tree (`tree:`): each entry a joint, the coordinate that moves it, and the link it moves,
// as URDF has them (the joint's origin in its parent link's frame, its axis in the joint frame, the link's inertial
// data in its own frame). Its equations come from the tree's recursions (tree_programs.h); a tree of at most
// kDerivedTreeJoints joints is also derived symbolically from L, as bodies in space, for its printed equations and
// as the recursions' test oracle.
#include <array>
#include <cmath>

#include "lagrangian_sim/model/inertia.h"
#include "system_file_reader.h"

namespace lagrangian_sim
{
using GiNaC::ex;

// The tree's numbers in symbols exactly: an axis's 0s and 1s as integers, not floating-point GiNaC numbers.
template <>
ex number<ex>(double v)
{
  return exactValue(v);
}

namespace
{
// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), fixed axes.
std::array<ex, 9> rollPitchYawRotation(const std::array<ex, 3>& rpy)
{
  return rotationProduct(rotationProduct(elementaryRotation(2, rpy[2]), elementaryRotation(1, rpy[1])),
                         elementaryRotation(0, rpy[0]));
}
}  // namespace

SystemFile SystemFileReader::readTreeFile()
{
  if (root_["dimension"] && d_.dimension != 3)
    r_.fail(root_["dimension"], "a tree's links are bodies in space: dimension 3 (or none)");
  d_.dimension = 3;
  dim_ = 3;
  components_ = "[x, y, z] (world axes, e_z up)";
  readTreeJoints();
  makeSymbolTables();
  readTreeLinks();
  readInitialState();
  checkTreeInertias();
  // n = 6B - K_H: each joint leaves one of a body's six freedoms.
  d_.holonomic_constraints = static_cast<int>(5 * n_);
  f_.derived = false;  // deriveTreeFile, when asked: the model needs only the recursions
  return std::move(f_);
}

void SystemFileReader::readTreeJoints()
{
  tree_ = root_["tree"];
  if (!tree_.IsSequence() || tree_.size() == 0)
    r_.fail(tree_, "tree must be a list of {joint, type, parent, link, origin, axis, mass, center, inertia or shape}");
  std::map<std::string, int> links;
  for (std::size_t j = 0; j < tree_.size(); ++j)
  {
    const YAML::Node e = tree_[j];
    const std::string what = "tree entry " + std::to_string(j + 1);
    r_.keys(e, what,
            {"joint", "type", "parent", "link", "origin", "axis", "mass", "center", "inertia", "shape", "domain",
             "description"});
    for (const char* key : {"joint", "link", "axis", "mass"})
      if (!e[key])
        r_.fail(e, what + " has no " + key);
    BasicTreeLink<ex> link;
    link.joint = r_.name(e["joint"], what + ": joint");
    link.name = r_.name(e["link"], what + ": link");
    const std::string type = e["type"] ? r_.text(e["type"], what + ": type") : "revolute";
    if (type != "revolute" && type != "prismatic")
      r_.fail(e["type"], what + ": type must be revolute (a turn about the axis) or prismatic (a slide along it)");
    link.type = type == "revolute" ? BasicTreeLink<ex>::Joint::kRevolute : BasicTreeLink<ex>::Joint::kPrismatic;
    const std::string parent = e["parent"] ? r_.name(e["parent"], what + ": parent") : "world";
    if (parent != "world")
    {
      const auto found = links.find(parent);
      if (found == links.end())
        r_.fail(e["parent"], what + ": the parent link '" + parent +
                                 "' is not one of the entries before (or world, the fixed frame)");
      link.parent = found->second;
    }
    claim(link.joint, e["joint"]);
    claim(link.joint + "_dot", e["joint"]);
    claim(link.name, e["link"]);
    links[link.name] = static_cast<int>(j);
    f_.coordinates.push_back({link.joint, type == "revolute" ? "rad" : "m",
                              e["description"] ? r_.text(e["description"], what + ": description")
                                               : type + " joint moving link '" + link.name + "'"});
    std::array<double, 2> domain{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    if (const YAML::Node dn = e["domain"])
    {
      if (!dn.IsSequence() || dn.size() != 2)
        r_.fail(dn, "joint '" + link.joint + "': domain must be [lo, hi]");
      domain = {r_.number(dn[0], "domain"), r_.number(dn[1], "domain")};
      if (!(domain[0] < domain[1]))
        r_.fail(dn, "joint '" + link.joint + "': domain [lo, hi] needs lo < hi");
    }
    f_.domains.push_back(domain);
    d_.q.push_back(detail::makeSymbol(link.joint));
    d_.qd.push_back(detail::makeSymbol(link.joint + "_dot"));
    d_.qdd.push_back(detail::makeSymbol(link.joint + "_ddot"));
    f_.tree.links.push_back(link);
  }
  n_ = d_.q.size();
  direct_.assign(n_, ex(0));
}

std::array<ex, 3> SystemFileReader::readTreeVector(const YAML::Node& n, const std::string& what)
{
  if (!n.IsSequence() || n.size() != 3)
    r_.fail(n, what + " must be [x, y, z]");
  std::array<ex, 3> v;
  for (std::size_t c = 0; c < 3; ++c)
    v[c] = r_.expression(n[c], what + "[" + std::to_string(c) + "]", of_parameters_);
  return v;
}

void SystemFileReader::readTreeLinks()
{
  f_.tree.name = d_.system;
  for (std::size_t j = 0; j < tree_.size(); ++j)
  {
    const YAML::Node e = tree_[j];
    BasicTreeLink<ex>& link = f_.tree.links[j];
    const std::string of = "joint '" + link.joint + "': ";
    if (const YAML::Node origin = e["origin"])
    {
      r_.keys(origin, of + "origin", {"xyz", "rpy"});
      if (origin["xyz"])
        link.origin_translation = readTreeVector(origin["xyz"], of + "origin xyz");
      if (origin["rpy"])
        link.origin_rotation = rollPitchYawRotation(readTreeVector(origin["rpy"], of + "origin rpy"));
    }
    const YAML::Node axis = e["axis"];
    if (!axis.IsSequence() || axis.size() != 3)
      r_.fail(axis, of + "axis must be [x, y, z] (numbers, in the joint frame)");
    double norm = 0.0;
    for (std::size_t c = 0; c < 3; ++c)
    {
      link.axis[c] = r_.number(axis[c], of + "axis[" + std::to_string(c) + "]");
      norm += link.axis[c] * link.axis[c];
    }
    if (!(norm > 0.0))
      r_.fail(axis, of + "axis must not be zero");
    for (double& a : link.axis)  // as URDF's parser does
      a /= std::sqrt(norm);
    // The link's inertial data, as a body in space's: its mass, its centre in its own frame, an inertia or a shape.
    const std::string of_link = "link '" + link.name + "': ";
    link.mass = r_.expression(e["mass"], of_link + "mass", of_parameters_);
    masses_.push_back(link.mass);
    if (e["center"])
      link.center = readTreeVector(e["center"], of_link + "center");
    BodyInfo info{link.name, "link '" + link.name + "', moved by joint '" + link.joint + "'", BodyInfo::kNone};
    info.spatial = true;
    std::array<ex, 3> size{ex(0), ex(0), ex(0)};
    if (const YAML::Node shape = e["shape"])
      link.inertia = readSpatialShape(shape, of_link, link.mass, info, size);
    if (const YAML::Node given = e["inertia"])
    {
      r_.keys(given, of_link + "inertia", {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"});
      const char* keys[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
      for (int k = 0; k < 6; ++k)
        link.inertia[k] =
            given[keys[k]] ? r_.expression(given[keys[k]], of_link + "inertia " + keys[k], of_parameters_) : ex(0);
    }
    f_.bodies.push_back(info);
    f_.body_sizes.push_back(size);
    // Drawn as a rod from its parent's centre (or the world's origin) to its own.
    f_.links.push_back({link.parent < 0 ? std::string() : f_.tree.links[link.parent].name, link.name});
  }
  f_.tree.gravity = {ex(0), ex(0), ex(-GiNaC::numeric(981, 100))};
  if (const YAML::Node gravity = root_["gravity"])
    f_.tree.gravity = readTreeVector(gravity, "gravity");
  f_.masses = masses_;
}

void SystemFileReader::checkTreeInertias() const
{
  const GiNaC::exmap at = initialValues();
  for (std::size_t j = 0; j < n_; ++j)
  {
    std::array<double, 6> inertia;
    for (int k = 0; k < 6; ++k)
      inertia[k] = realValueAt(f_.tree.links[j].inertia[k], at);
    const std::string violation = inertiaViolation(inertia);
    if (!violation.empty())
    {
      const YAML::Node e = tree_[j];
      r_.fail(e["inertia"] ? e["inertia"] : e, "link '" + f_.tree.links[j].name + "': " + violation);
    }
  }
}

void deriveTreeFile(SystemFile& f, const SymbolicOptions& options)
{
  if (f.tree.links.empty() || f.derived)
    return;
  // As bodies in space: each link's centre of mass and rotation by the tree's kinematics in symbols, its angular
  // velocity in its own axes by the recursion w_i = E_i w_parent + a_i q_i' (no simplification needed), U its weight.
  SymbolicDerivation& d = f.derivation;
  const std::size_t n = d.q.size(), links = f.tree.links.size();
  const std::vector<ex> q(d.q.begin(), d.q.end()), qd(d.qd.begin(), d.qd.end());
  // Each link's joint value and rate: a mimic's its leader's coordinate's, times its multiplier.
  const std::vector<ex> values = jointValues(f.tree, q.data()), joint_rates = jointValues(f.tree, qd.data(), true);
  const std::vector<LinkPose<ex>> poses = linkPoses(f.tree, values.data());
  std::vector<std::array<ex, 3>> rates(links);
  ex potential = 0;
  for (std::size_t i = 0; i < links; ++i)
  {
    const BasicTreeLink<ex>& link = f.tree.links[i];
    std::array<ex, 9> local = link.origin_rotation;  // the link's axes in its parent's: O turn(q)
    std::array<ex, 3> along{ex(0), ex(0), ex(0)};
    if (link.type == BasicTreeLink<ex>::Joint::kRevolute)
    {
      local = rotationProduct(local, tree_detail::turn(link.axis, values[i]));
      for (int a = 0; a < 3; ++a)
        along[a] = number<ex>(link.axis[a]) * joint_rates[i];
    }
    for (int a = 0; a < 3; ++a)
    {
      ex w = along[a];
      if (link.parent >= 0)
        for (int b = 0; b < 3; ++b)
          w += local[3 * b + a] * rates[link.parent][b];
      rates[i][a] = w;
    }
    d.body_names.push_back(link.name);
    d.positions.push_back(poses[i].center);
    d.body_rotations.push_back(poses[i].rotation);
    d.body_angular_velocities.push_back(rates[i]);
    d.body_rotation_matrices.push_back(false);
    const auto& in = link.inertia;
    d.body_inertia_tensors.push_back({in[0], in[3], in[4], in[3], in[1], in[5], in[4], in[5], in[2]});
    for (int c = 0; c < 3; ++c)
      potential -= link.mass * f.tree.gravity[c] * poses[i].center[c];
  }
  d.potential = potential;
  try
  {
    std::vector<ex> damping(n, ex(0));  // Q_j = -b_j q_j' (a mimic's -b a^2 q_j' on its leader's coordinate)
    const std::vector<int> coordinate = f.tree.coordinateOf();
    for (std::size_t i = 0; i < links; ++i)
    {
      const BasicTreeLink<ex>& l = f.tree.links[i];
      damping[coordinate[i]] -= l.damping * number<ex>(l.multiplier * l.multiplier) * d.qd[coordinate[i]];
    }
    completeDerivation(d, f.masses, {}, options, damping);
  }
  catch (const std::invalid_argument&)  // an option's own message: not in the file
  {
    throw;
  }
  catch (const std::exception& e)
  {
    failLater(f, "deriving the equations of motion", e, [&](const ex& x) { (void)x.expand(); });
  }
  f.derived = true;
}

}  // namespace lagrangian_sim
