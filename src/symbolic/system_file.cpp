#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/symbolic/urdf_system_file.h"

#include "lagrangian_sim/model/tree_programs.h"

#include "lagrangian_sim/symbolic/expression_compiler.h"
#include "lagrangian_sim/symbolic/expression_parser.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "system_file_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "lagrangian_sim/model/parameter_source.h"

namespace lagrangian_sim
{
using GiNaC::ex;

bool isSystemFilePath(const std::string& argument)
{
  const auto ends = [&](const std::string& suffix)
  {
    return argument.size() > suffix.size() &&
           argument.compare(argument.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends(".yaml") || ends(".yml") || isUrdfPath(argument);
}

std::string resolvePackageUrl(const std::string& url)
{
  const std::string scheme = "package://";
  if (url.compare(0, scheme.size(), scheme) != 0)
    return url;
  const std::string rest = url.substr(scheme.size());
  const std::size_t slash = rest.find('/');
  const std::string package = rest.substr(0, slash), path = slash == std::string::npos ? "" : rest.substr(slash);
  const auto split = [](const char* v)
  {
    std::vector<std::string> out;
    std::stringstream in(v ? v : "");
    for (std::string item; std::getline(in, item, ':');)
      if (!item.empty())
        out.push_back(item);
    return out;
  };
  // The package a directory holds: the <name> of its package.xml, as rospack reads it.
  const auto holds = [&](const std::filesystem::path& dir)
  {
    std::ifstream in(dir / "package.xml");
    if (!in)
      return false;
    std::stringstream text;
    text << in.rdbuf();
    static const std::regex name_tag("<name>\\s*([^<\\s]+)\\s*</name>");
    std::smatch m;
    const std::string xml = text.str();
    return std::regex_search(xml, m, name_tag) && m[1] == package;
  };
  // Along ROS_PACKAGE_PATH (an entry itself or the directories in it), then under <prefix>/share of every
  // CMAKE_PREFIX_PATH entry.
  std::error_code ec;
  for (const std::string& entry : split(std::getenv("ROS_PACKAGE_PATH")))
  {
    if (holds(entry))
      return entry + path;
    for (const auto& sub : std::filesystem::directory_iterator(entry, ec))
      if (sub.is_directory(ec) && holds(sub.path()))
        return sub.path().string() + path;
  }
  for (const std::string& prefix : split(std::getenv("CMAKE_PREFIX_PATH")))
    if (holds(std::filesystem::path(prefix) / "share" / package))
      return prefix + "/share/" + package + path;
  throw std::invalid_argument("the package '" + package + "' of " + url +
                              " is not found along ROS_PACKAGE_PATH or CMAKE_PREFIX_PATH");
}

std::string readFileText(const std::string& path, std::size_t limit, const std::string& what)
{
  const std::string resolved = resolvePackageUrl(path);
  if (std::filesystem::is_directory(resolved))
    throw std::invalid_argument(path + ": cannot be read: it is a directory");
  errno = 0;
  std::ifstream in(resolved, std::ios::binary);
  if (!in)  // why, as open(2) said: no such file, permission denied
    throw std::invalid_argument(path + ": cannot be read" + (errno ? std::string(": ") + std::strerror(errno) : ""));
  // In pieces, and no more than the limit (a device or a huge file would otherwise be read whole first).
  std::string text;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0)
  {
    text.append(piece, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit)
      throw std::invalid_argument(path + ": larger than " + std::to_string(limit) + " bytes, the limit on " + what);
  }
  return text;
}

SystemFile readSystemFile(const std::string& path, const SymbolicOptions& options)
{
  if (isUrdfPath(path))
    return readUrdfSystemFile(path);
  return parseSystemFile(readFileText(path, kMaxSystemFileSize, "a system file"), path, options);
}

SystemFile parseSystemFile(const std::string& text, const std::string& source, const SymbolicOptions& options)
{
  return SystemFileReader(text, source, options).read();
}

namespace
{
// The parameters' symbols at f.parameter_values, each checked against its min.
GiNaC::exmap parameterValues(const SystemFile& f)
{
  const SymbolicDerivation& d = f.derivation;
  GiNaC::exmap at;
  for (std::size_t i = 0; i < d.parameters.size(); ++i)
  {
    const double v = f.parameter_values[i];
    if (!std::isfinite(v) || v < f.parameter_mins[i])
    {
      std::ostringstream msg;
      msg << d.system << ": parameter '" << f.parameters[i].name << "' must be finite and at least "
          << f.parameter_mins[i] << ", got " << v;
      throw std::invalid_argument(msg.str());
    }
    at[d.parameters[i]] = exactValue(v);
  }
  return at;
}

// The bodies with their shapes' sizes at these parameter values.
std::vector<BodyInfo> bodyInfo(const SystemFile& f, const GiNaC::exmap& at)
{
  std::vector<BodyInfo> out = f.bodies;
  for (std::size_t b = 0; b < out.size(); ++b)
    for (std::size_t c = 0; c < 3; ++c)
    {
      const ex v = GiNaC::evalf(f.body_sizes[b][c].subs(at));
      out[b].size[c] = GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : 0.0;
    }
  return out;
}

// What a file's model says of itself, whichever route compiles its programs.
void describeFile(const SystemFile& f, const GiNaC::exmap& at, CompiledSystem& c)
{
  const SymbolicDerivation& d = f.derivation;
  SystemDescription& desc = c.description;
  desc.name = d.system;
  desc.title = d.title;
  desc.coordinates = f.coordinates;
  desc.particles = f.particles;
  desc.inputs = f.inputs;
  desc.default_position = f.initial_position;
  desc.default_velocity = f.initial_velocity;
  desc.default_state_description = "the file's initial state";
  // K_H less the constraints the coordinates keep (which the description lists as constraints).
  desc.eliminated_constraints = d.holonomic_constraints - static_cast<int>(d.constraints.size());
  desc.parameters = f.parameters;
  c.domains = f.domains;
  desc.frames = f.frames;
  desc.following_joints = f.following_joints;
  // A tf frame at each particle's r_i(q): positions written as any functions of q are no joint chain.
  for (std::size_t i = 0; f.frames.empty() && i < f.particles.size(); ++i)
    desc.frames.push_back(
        {f.particles[i].name, "", static_cast<int>(i), FrameInfo::kParticle, -1, {{0, 0, 0}}, {{0, 0, 0}}});
  // A body's frame at its centre of mass, turned by its angle.
  for (std::size_t b = 0; f.frames.empty() && b < f.bodies.size(); ++b)
  {
    FrameInfo frame{f.bodies[b].name, "",         static_cast<int>(f.particles.size() + b), FrameInfo::kParticle, -1,
                    {{0, 0, 0}},      {{0, 0, 0}}};
    frame.body = static_cast<int>(b);
    desc.frames.push_back(frame);
  }

  desc.bodies = bodyInfo(f, at);
  for (std::size_t i = 0; i < d.parameters.size(); ++i)
    desc.parameters[i].value = f.parameter_values[i];

  if (!d.constraints.empty())
  {
    desc.formulation = "constrained";
    for (std::size_t k = 0; k < d.constraints.size(); ++k)
      desc.constraints.push_back(
          {d.constraint_names[k], f.constraint_descriptions[k],
           !f.constraint_force_descriptions[k].empty()
               ? f.constraint_force_descriptions[k]
               : "lambda |grad f|: the constraint's generalised force along its unit normal grad f / |grad f| "
                 "(positive towards f > 0; N where the coordinates are a particle's Cartesian ones)"});
  }
  for (std::size_t k = 0; k < d.unilateral_names.size(); ++k)
    desc.unilateral_constraints.push_back(
        {d.unilateral_names[k], f.unilateral_descriptions[k],
         k < f.unilateral_force_descriptions.size() && !f.unilateral_force_descriptions[k].empty()
             ? f.unilateral_force_descriptions[k]
             : "lambda |grad f|: the contact's push along the unit normal grad f / |grad f| while active (>= 0), 0 "
               "otherwise"});
  for (std::size_t k = 0; k < d.velocity_constraint_names.size(); ++k)
    desc.velocity_constraints.push_back(
        {d.velocity_constraint_names[k], f.velocity_constraint_descriptions[k],
         !f.velocity_constraint_force_descriptions[k].empty()
             ? f.velocity_constraint_force_descriptions[k]
             : "nu |a|: the constraint's generalised force A^T nu along its unit normal a / |a| (a the coefficients)"});
}

std::shared_ptr<const CompiledModel> compileAtParameterValues(const SystemFile& f)
{
  const GiNaC::exmap at = parameterValues(f);
  CompiledSystem c;
  describeFile(f, at, c);
  compilePrograms(f.derivation, at, c);
  return std::make_shared<const CompiledModel>(std::move(c));
}

// The file's tree at the parameters' values.
KinematicTree numericTree(const SystemFile& f, const GiNaC::exmap& at)
{
  KinematicTree tree;
  tree.name = f.source;  // what its checks' messages begin with
  const auto value = [&](const ex& e, const std::string& what)
  {
    const double v = realValueAt(e, at);
    if (!std::isfinite(v))
      throw std::invalid_argument(f.source + ": " + what + " is not a finite number at the parameters' values");
    return v;
  };
  for (const BasicTreeLink<ex>& l : f.tree.links)
  {
    TreeLink link;
    link.name = l.name;
    link.joint = l.joint;
    link.parent = l.parent;
    link.type =
        l.type == BasicTreeLink<ex>::Joint::kRevolute ? TreeLink::Joint::kRevolute : TreeLink::Joint::kPrismatic;
    link.axis = l.axis;
    const std::string of = "joint '" + l.joint + "': ";
    for (int k = 0; k < 3; ++k)
    {
      link.origin_translation[k] = value(l.origin_translation[k], of + "the origin");
      link.center[k] = value(l.center[k], "link '" + l.name + "': the centre of mass");
    }
    for (int k = 0; k < 9; ++k)
      link.origin_rotation[k] = value(l.origin_rotation[k], of + "the origin's rotation");
    for (int k = 0; k < 6; ++k)
      link.inertia[k] = value(l.inertia[k], "link '" + l.name + "': the inertia");
    link.mass = value(l.mass, "link '" + l.name + "': the mass");
    link.damping = value(l.damping, of + "the damping");
    link.mimic = l.mimic;
    link.multiplier = l.multiplier;
    link.offset = l.offset;
    tree.links.push_back(link);
  }
  for (int k = 0; k < 3; ++k)
    tree.gravity[k] = value(f.tree.gravity[k], "gravity");
  return tree;
}

// M(q0) positive definite: the joints determine the links' motion there (a link with neither mass nor inertia
// about its joint's axis beyond it leaves its joint's q'' undetermined).
void checkTreeMassMatrix(const Model& model, const SystemFile& f)
{
  const int n = model.coordinateCount();
  State s{Eigen::Map<const Eigen::VectorXd>(f.initial_position.data(), n), Eigen::VectorXd::Zero(n)};
  const Eigen::MatrixXd m = model.dynamics(s, 0.0, model.zeroInput()).mass_matrix;
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  const double scale = m.diagonal().cwiseAbs().maxCoeff();
  for (int j = 0; j < n; ++j)
    if (llt.info() != Eigen::Success || !(llt.matrixL()(j, j) * llt.matrixL()(j, j) > 1e-12 * scale))
      throw std::invalid_argument(f.source + ": the mass matrix is singular at the initial state, first at joint '" +
                                  f.coordinates[static_cast<std::size_t>(j)].name +
                                  "': a link with neither mass nor inertia about its joint's axis beyond it");
}

std::shared_ptr<const CompiledModel> compileTreeAtParameterValues(const SystemFile& f)
{
  const GiNaC::exmap at = parameterValues(f);
  CompiledSystem described;
  describeFile(f, at, described);
  CompiledSystem c = compileTree(numericTree(f, at), std::move(described.description));
  c.domains = std::move(described.domains);
  compileUnilateralConstraints(f.derivation, at, c);
  auto model = std::make_shared<const CompiledModel>(std::move(c));
  checkTreeMassMatrix(*model, f);
  return model;
}
}  // namespace

std::shared_ptr<const CompiledModel> compileSystemModel(const SystemFile& f)
{
  if (!f.tree.links.empty())
    return compileTreeAtParameterValues(f);
  return compileDerivedModel(f);
}

std::shared_ptr<const CompiledModel> compileDerivedModel(const SystemFile& f)
{
  if (!f.derived)
    throw std::invalid_argument(f.source + ": the tree's equations are not derived from L (deriveTreeFile first)");
  const GiNaC::exmap at = parameterValues(f);  // a parameter below its min: refused by name, before anything else
  try
  {
    return compileAtParameterValues(f);
  }
  catch (const std::exception& e)
  {
    // Named by the first of the file's expressions that fails to compile on its own at these values.
    std::vector<GiNaC::symbol> zt;
    for (const auto* group : {&f.derivation.q, &f.derivation.qd, &f.derivation.inputs})
      zt.insert(zt.end(), group->begin(), group->end());
    zt.push_back(timeSymbol());
    std::ostringstream values;
    for (std::size_t i = 0; i < f.parameters.size(); ++i)
      values << (i ? ", " : "") << f.parameters[i].name << " = " << f.parameter_values[i];
    failLater(f,
              "compiling the equations of motion" +
                  (f.parameters.empty() ? std::string() : " at the parameter values (" + values.str() + ")"),
              e, [&](const ex& x) { compileExpressions({x.subs(at)}, zt); });
  }
}

Presentation compileSystemPresentation(const SystemFile& f)
{
  const GiNaC::exmap at = parameterValues(f);
  std::vector<double> masses;
  for (const ex& m : f.masses)
  {
    const ex v = GiNaC::evalf(m.subs(at));
    masses.push_back(GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : 0.0);
  }
  SystemDescription description;
  description.particles = f.particles;
  description.bodies = bodyInfo(f, at);
  Presentation p;
  p.visuals = [description, masses, links = f.links](double density)
  { return particleVisuals(description, masses, links, density); };
  return p;
}

Formulations compileSystemFormulations(const SystemFile& f)
{
  Formulations out;
  out.minimal = compileSystemModel(f);
  // A file's constraints (of either kind) are kept in its own coordinates: one model, integrated as a DAE.
  if (out.minimal->keepsConstraints())
    out.constrained = out.minimal;
  out.presentation = compileSystemPresentation(f);
  return out;
}

void readParameterValues(SystemFile& f, ParameterSource& source)
{
  for (std::size_t i = 0; i < f.parameters.size(); ++i)
    f.parameter_values[i] = source.number(f.parameters[i].name, f.parameter_values[i], f.parameters[i].unit);
}

void printWarnings(const SystemFile& file, std::ostream& out)
{
  for (const std::string& w : file.warnings)
    out << "warning: " << w << "\n";
}

Formulations makeToolFormulations(const std::string& system, ParameterSource& source)
{
  if (!isSystemFilePath(system))
    return makeFormulations(system, source);
  SystemFile f = readSystemFile(system);
  printWarnings(f);
  readParameterValues(f, source);
  return compileSystemFormulations(f);
}

std::shared_ptr<const Model> makeToolModel(const std::string& system, ParameterSource& source)
{
  if (!isSystemFilePath(system))
    return makeModel(system, source);
  SystemFile f = readSystemFile(system);
  printWarnings(f);
  readParameterValues(f, source);
  return compileSystemModel(f);
}

}  // namespace lagrangian_sim
