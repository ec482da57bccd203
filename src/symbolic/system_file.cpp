#include "lagrangian_sim/symbolic/system_file.h"

#include "lagrangian_sim/symbolic/expression_compiler.h"
#include "lagrangian_sim/symbolic/expression_parser.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/registry.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "lagrangian_sim/model/parameter_source.h"

namespace lagrangian_sim
{
namespace
{
using GiNaC::ex;

// Where a node is, and what went wrong there: "<source>:<line>:<column>: <what>" (1-based, as editors count).
class Reader
{
public:
  /// Every expression read is added to `expressions`, with its place.
  Reader(std::string source, std::vector<SystemFileExpression>& expressions)
      : source_(std::move(source)), expressions_(&expressions)
  {
  }

  /// "<source>:<line>:<column>" of a node.
  std::string place(const YAML::Node& at) const
  {
    const YAML::Mark m = at.Mark();
    std::ostringstream out;
    out << source_;
    if (m.line >= 0)
      out << ":" << m.line + 1 << ":" << m.column + 1;
    return out.str();
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const
  {
    throw std::invalid_argument(place(at) + ": " + what);
  }

  // The keys of a mapping, each one of `allowed`.
  void keys(const YAML::Node& map, const std::string& what, const std::vector<std::string>& allowed) const
  {
    if (!map.IsMap())
      fail(map, what + " must be a mapping");
    for (const auto& kv : map)
    {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      {
        std::string list;
        for (const auto& a : allowed)
          list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + key + "' in " + what + " (known: " + list + ")");
      }
    }
  }

  std::string text(const YAML::Node& n, const std::string& what) const
  {
    if (!n.IsScalar())
      fail(n, what + " must be a single value");
    return n.as<std::string>();
  }

  double number(const YAML::Node& n, const std::string& what) const
  {
    const std::string t = text(n, what);
    double v = 0.0;
    try
    {
      v = parseNumber(what, t);
    }
    catch (const std::invalid_argument& e)
    {
      fail(n, e.what());
    }
    if (!std::isfinite(v))
      fail(n, what + " must be finite, got '" + t + "'");
    return v;
  }

  std::string name(const YAML::Node& n, const std::string& what) const
  {
    static const std::regex identifier("[A-Za-z][A-Za-z0-9_]*");
    const std::string t = text(n, what);
    if (!std::regex_match(t, identifier))
      fail(n, what + " '" + t + "' must be a name: a letter, then letters, digits or '_'");
    return t;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t size) const
  {
    if (!n.IsSequence() || n.size() != size)
      fail(n, what + " must be a list of " + std::to_string(size) + " numbers (one per coordinate)");
    std::vector<double> v;
    for (std::size_t i = 0; i < size; ++i)
      v.push_back(number(n[i], what + "[" + std::to_string(i) + "]"));
    return v;
  }

  // An expression over the symbols in `known` (the ones its key may use), by GiNaC's parser.
  ex expression(const YAML::Node& n, const std::string& what, const GiNaC::symtab& known) const
  {
    const std::string t = text(n, what);
    ex e;
    try
    {
      GiNaC::parser reader(known, false);  // unknown names become new symbols, found and named below
      e = parseExpression(reader, t);
    }
    catch (const std::invalid_argument& err)
    {
      fail(n, what + " '" + expressionExcerpt(t) + "' does not parse: " + err.what());
    }
    std::set<std::string> unknown;
    for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_a<GiNaC::symbol>(*it) && !known.count(GiNaC::ex_to<GiNaC::symbol>(*it).get_name()))
        unknown.insert(GiNaC::ex_to<GiNaC::symbol>(*it).get_name());
    if (!unknown.empty())
    {
      const std::string first = *unknown.begin();
      std::string list;
      for (const auto& [k, _] : known)
        list += (list.empty() ? "" : ", ") + k;
      fail(n,
           what + " '" + expressionExcerpt(t) + "' uses the unknown symbol '" + first + "' (known here: " + list + ")");
    }
    expressions_->push_back({place(n) + ": " + what, e});
    return e;
  }

private:
  std::string source_;
  std::vector<SystemFileExpression>* expressions_;
};

// A failure of a later stage (in GiNaC, while deriving or evaluating), named by the first of the file's expressions
// that `probe` makes fail on its own, or else by `fallback` (a place in the file): never a library's message alone.
[[noreturn]] void failLater(const SystemFile& f, const std::string& stage, const std::exception& e,
                            const std::function<void(const ex&)>& probe, const std::string& fallback = {})
{
  for (const SystemFileExpression& x : f.expressions)
    try
    {
      probe(x.expression);
    }
    catch (const std::exception& own)
    {
      throw std::invalid_argument(x.place + ": " + stage + ": " + own.what());
    }
  throw std::invalid_argument((fallback.empty() ? f.source : fallback) + ": " + stage + ": " + e.what());
}

struct Parameter
{
  std::string name, symbol, unit, description;
  double value = 0.0, min = -std::numeric_limits<double>::infinity();
};

}  // namespace

bool isSystemFilePath(const std::string& argument)
{
  const auto ends = [&](const std::string& suffix)
  {
    return argument.size() > suffix.size() &&
           argument.compare(argument.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends(".yaml") || ends(".yml");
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

SystemFile readSystemFile(const std::string& path, const SymbolicOptions& options)
{
  std::ifstream in(resolvePackageUrl(path), std::ios::binary);
  if (!in)
    throw std::invalid_argument(path + ": cannot be read");
  // Read no more than a system file can be (a device or a huge file would otherwise be read whole first).
  std::string text(kMaxSystemFileSize + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSystemFileSize)
    throw std::invalid_argument(path + ": larger than " + std::to_string(kMaxSystemFileSize) +
                                " bytes, the limit on a system file");
  return parseSystemFile(text, path, options);
}

SystemFile parseSystemFile(const std::string& text, const std::string& source, const SymbolicOptions& options)
{
  SystemFile f;
  f.source = source;
  const Reader r(source, f.expressions);
  YAML::Node root;
  try
  {
    root = YAML::Load(text);
  }
  catch (const YAML::ParserException& e)
  {
    std::ostringstream msg;
    msg << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": YAML syntax: " << e.msg;
    throw std::invalid_argument(msg.str());
  }
  if (!root.IsMap())
    r.fail(root, "a system file is a mapping with name, parameters, coordinates, particles, potential and inputs");
  r.keys(root, "the system file",
         {"name", "description", "dimension", "parameters", "coordinates", "particles", "bodies", "potential", "inputs",
          "initial_position", "initial_velocity", "links", "lagrangian", "constraints", "velocity_constraints"});
  for (const char* required : {"name", "coordinates"})
    if (!root[required])
      r.fail(root, std::string("the key '") + required + "' is missing");
  if (!root["particles"] && !root["bodies"] && !root["lagrangian"])
    r.fail(root, "the key 'particles' is missing (or 'bodies', or give the Lagrangian itself as 'lagrangian')");

  SymbolicDerivation& d = f.derivation;
  d.system = r.name(root["name"], "name");
  if (root["dimension"])
  {
    const double dimension = r.number(root["dimension"], "dimension");
    if (dimension != 2.0 && dimension != 3.0)
      r.fail(root["dimension"], "dimension must be 2 (the notes' plane, the default) or 3 (space, e_z = e_x x e_y)");
    d.dimension = static_cast<int>(dimension);
  }
  const auto dim = static_cast<std::size_t>(d.dimension);
  const std::string components = dim == 2 ? "[x, y] (the notes' plane, e_y up)" : "[x, y, z] (e_y up, e_z = e_x x e_y)";
  f.description = root["description"] ? r.text(root["description"], "description") : "";
  d.title = f.description.empty() ? d.system : f.description;

  // Every name once, across parameters (by symbol), coordinates, their rates, inputs and particles.
  std::map<std::string, YAML::Node> names;
  const auto claim = [&](const std::string& name, const YAML::Node& at)
  {
    if (name == "t")
      r.fail(at, "the name 't' is time, which positions, U, L and forces may use: name this something else");
    if (name == "I" || name == "Pi" || name == "Euler" || name == "Catalan")
      r.fail(at, "the name '" + name +
                     "' is a constant in expressions (I the imaginary unit, Pi, Euler's and Catalan's constants): "
                     "name this something else");
    if (!names.emplace(name, at).second)
      r.fail(at, "the name '" + name + "' is used twice");
  };

  std::vector<Parameter> parameters;
  if (root["parameters"])
  {
    if (!root["parameters"].IsMap())
      r.fail(root["parameters"], "parameters must be a mapping of name: value or name: {value, unit, ...}");
    for (const auto& kv : root["parameters"])
    {
      Parameter p;
      p.name = r.name(kv.first, "a parameter's name");
      const std::string what = "parameter '" + p.name + "'";
      p.symbol = p.name;
      if (kv.second.IsMap())
      {
        r.keys(kv.second, what, {"value", "unit", "symbol", "min", "description"});
        if (!kv.second["value"])
          r.fail(kv.second, what + " has no value");
        p.value = r.number(kv.second["value"], what + ": value");
        if (kv.second["unit"])
          p.unit = r.text(kv.second["unit"], what + ": unit");
        if (kv.second["symbol"])
          p.symbol = r.name(kv.second["symbol"], what + ": symbol");
        if (kv.second["min"])
          p.min = r.number(kv.second["min"], what + ": min");
        if (kv.second["description"])
          p.description = r.text(kv.second["description"], what + ": description");
      }
      else
        p.value = r.number(kv.second, what);
      if (p.value < p.min)
      {
        std::ostringstream msg;
        msg << what << " is " << p.value << ", below its min " << p.min;
        r.fail(kv.second, msg.str());
      }
      claim(p.symbol, kv.first);
      parameters.push_back(p);
    }
  }

  const YAML::Node coordinates = root["coordinates"];
  if (!coordinates.IsSequence() || coordinates.size() == 0)
    r.fail(coordinates, "coordinates must be a list of {name, unit, domain}");
  for (std::size_t j = 0; j < coordinates.size(); ++j)
  {
    const std::string what = "coordinate " + std::to_string(j + 1);
    r.keys(coordinates[j], what, {"name", "unit", "domain", "description"});
    if (!coordinates[j]["name"])
      r.fail(coordinates[j], what + " has no name");
    const std::string name = r.name(coordinates[j]["name"], what + ": name");
    f.coordinates.push_back({name, coordinates[j]["unit"] ? r.text(coordinates[j]["unit"], what + ": unit") : "",
                             coordinates[j]["description"] ? r.text(coordinates[j]["description"], what) : ""});
    claim(name, coordinates[j]["name"]);
    claim(name + "_dot", coordinates[j]["name"]);
    std::array<double, 2> domain{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    if (coordinates[j]["domain"])
    {
      const YAML::Node dn = coordinates[j]["domain"];
      if (!dn.IsSequence() || dn.size() != 2)
        r.fail(dn, "coordinate '" + name + "': domain must be [lo, hi]");
      domain = {r.number(dn[0], "domain"), r.number(dn[1], "domain")};
      if (!(domain[0] < domain[1]))
        r.fail(dn, "coordinate '" + name + "': domain [lo, hi] needs lo < hi");
    }
    f.domains.push_back(domain);
    d.q.push_back(detail::makeSymbol(name));
    d.qd.push_back(detail::makeSymbol(name + "_dot"));
    d.qdd.push_back(detail::makeSymbol(name + "_ddot"));
  }
  const std::size_t n = d.q.size();

  // The symbols each kind of expression may use.
  GiNaC::symtab of_parameters, of_positions, of_forces;
  for (const Parameter& p : parameters)
  {
    d.parameters.push_back(detail::makeSymbol(p.symbol));
    d.parameter_units.push_back(p.unit);
    d.parameter_names.push_back(p.name);
    f.parameter_values.push_back(p.value);
    f.parameters.push_back({p.name, p.symbol, p.unit, p.value,
                            p.min > 0.0    ? ParameterDomain::kPositive
                            : p.min == 0.0 ? ParameterDomain::kNonNegative
                                           : ParameterDomain::kFinite,
                            p.description, p.value});
    f.parameter_mins.push_back(p.min);
    of_parameters[p.symbol] = d.parameters.back();
  }
  // Time t may enter everything but the masses and parameters: positions r_i(q, t) of a rheonomic system, U(q, t),
  // L(q, q', t), forces.
  of_positions = of_parameters;
  of_positions["t"] = timeSymbol();
  for (const auto& s : d.q)
    of_positions[s.get_name()] = s;
  of_forces = of_positions;
  for (const auto& s : d.qd)
    of_forces[s.get_name()] = s;

  const YAML::Node inputs = root["inputs"];
  if (inputs && !inputs.IsSequence())
    r.fail(inputs,
           "inputs must be a list of {name, particle, force}, {name, body, force, point}, {name, body, torque} "
           "or {name, generalized_force}");
  if (inputs)
    for (std::size_t k = 0; k < inputs.size(); ++k)
    {
      const std::string what = "input " + std::to_string(k + 1);
      r.keys(inputs[k], what,
             {"name", "particle", "body", "force", "point", "torque", "generalized_force", "unit", "description"});
      if (!inputs[k]["name"])
        r.fail(inputs[k], what + " has no name");
      const std::string name = r.name(inputs[k]["name"], what + ": name");
      claim(name, inputs[k]["name"]);
      d.inputs.push_back(detail::makeSymbol(name));
      f.inputs.push_back({name, inputs[k]["unit"] ? r.text(inputs[k]["unit"], what + ": unit") : "",
                          inputs[k]["description"] ? r.text(inputs[k]["description"], what + ": description") : ""});
      of_forces[name] = d.inputs.back();
    }

  const YAML::Node particles = root["particles"] ? root["particles"] : YAML::Node(YAML::NodeType::Sequence);
  if (!particles.IsSequence() || (particles.size() == 0 && !root["bodies"] && !root["lagrangian"]))
    r.fail(particles, "particles must be a list of {name, mass, position}");
  std::vector<ex> masses;
  std::map<std::string, std::size_t> particle_index;
  for (std::size_t i = 0; i < particles.size(); ++i)
  {
    const std::string what = "particle " + std::to_string(i + 1);
    r.keys(particles[i], what, {"name", "mass", "position", "description"});
    for (const char* key : {"name", "mass", "position"})
      if (!particles[i][key])
        r.fail(particles[i], what + " has no " + key);
    const std::string name = r.name(particles[i]["name"], what + ": name");
    claim(name, particles[i]["name"]);
    particle_index[name] = i;
    d.particle_names.push_back(name);
    f.particles.push_back(
        {name, particles[i]["description"] ? r.text(particles[i]["description"], what + ": description") : ""});
    masses.push_back(r.expression(particles[i]["mass"], "particle '" + name + "': mass", of_parameters));
    const YAML::Node position = particles[i]["position"];
    if (!position.IsSequence() || position.size() != dim)
      r.fail(position, "particle '" + name + "': position must be " + components);
    std::array<ex, 3> ri{ex(0), ex(0), ex(0)};
    for (std::size_t c = 0; c < dim; ++c)
      ri[c] =
          r.expression(position[c], "particle '" + name + "': position " + std::string(1, char('x' + c)), of_positions);
    d.positions.push_back(ri);
  }
  d.particles = static_cast<int>(particles.size());

  // Planar rigid bodies: the centre of mass moves as a particle of the body's mass (listed after the particles), and
  // T gains I phi'^2 / 2, with I given or following from the shape.
  const YAML::Node bodies = root["bodies"] ? root["bodies"] : YAML::Node(YAML::NodeType::Sequence);
  if (!bodies.IsSequence())
    r.fail(bodies, "bodies must be a list of {name, mass, position, angle, inertia or shape}");
  if (bodies.size() > 0 && dim != 2)
    r.fail(bodies,
           "bodies are planar rigid bodies (dimension 2): a body in space, with its orientation and inertia "
           "tensor, is not supported");
  std::map<std::string, std::size_t> body_index;
  for (std::size_t b = 0; b < bodies.size(); ++b)
  {
    const YAML::Node body = bodies[b];
    const std::string what = "body " + std::to_string(b + 1);
    r.keys(body, what, {"name", "mass", "position", "angle", "inertia", "shape", "description"});
    for (const char* key : {"name", "mass", "position", "angle"})
      if (!body[key])
        r.fail(body, what + " has no " + key);
    if (!body["inertia"] && !body["shape"])
      r.fail(body, what + " has neither inertia (about its centre of mass, kg m^2) nor a shape it follows from");
    const std::string name = r.name(body["name"], what + ": name");
    claim(name, body["name"]);
    body_index[name] = b;
    const std::string of = "body '" + name + "': ";
    d.body_names.push_back(name);
    masses.push_back(r.expression(body["mass"], of + "mass", of_parameters));
    const YAML::Node position = body["position"];
    if (!position.IsSequence() || position.size() != 2)
      r.fail(position, of + "position must be [x, y] (its centre of mass in the notes' plane, e_y up)");
    d.positions.push_back({r.expression(position[0], of + "position x", of_positions),
                           r.expression(position[1], of + "position y", of_positions), ex(0)});
    d.body_angles.push_back(r.expression(body["angle"], of + "angle", of_positions));
    BodyInfo info{name,
                  body["description"] ? r.text(body["description"], what + ": description") : "",
                  BodyInfo::kNone,
                  {{0.0, 0.0}}};
    std::array<ex, 2> size{ex(0), ex(0)};
    ex inertia = 0;
    if (const YAML::Node shape = body["shape"])
    {
      if (!shape.IsMap() || shape.size() != 1)
        r.fail(shape, of + "shape must be one of {rod: length}, {disk: radius}, {box: [width, height]}");
      const std::string kind = r.text(shape.begin()->first, of + "shape");
      const YAML::Node value = shape.begin()->second;
      const ex& m = masses.back();
      if (kind == "rod" || kind == "disk")
      {
        size[0] = r.expression(value, of + "shape " + kind, of_parameters);
        info.shape = kind == "rod" ? BodyInfo::kRod : BodyInfo::kDisk;
        inertia = kind == "rod" ? m * size[0] * size[0] / 12 : m * size[0] * size[0] / 2;
      }
      else if (kind == "box")
      {
        if (!value.IsSequence() || value.size() != 2)
          r.fail(value, of + "shape box must be [width, height] (along the body's x and y axes)");
        for (std::size_t c = 0; c < 2; ++c)
          size[c] = r.expression(value[c], of + "shape box", of_parameters);
        info.shape = BodyInfo::kBox;
        inertia = m * (size[0] * size[0] + size[1] * size[1]) / 12;
      }
      else
        r.fail(shape, of + "unknown shape '" + kind + "': rod (length), disk (radius) or box ([width, height])");
    }
    // A given inertia wins over the shape's (which is then drawing only): a rod with a bob on its end, say.
    if (body["inertia"])
      inertia = r.expression(body["inertia"], of + "inertia", of_parameters);
    d.body_inertias.push_back(inertia);
    f.bodies.push_back(info);
    f.body_sizes.push_back(size);
  }

  const std::size_t coordinates_before = dim * particles.size() + 3 * bodies.size();
  // A `lagrangian` term may bring coordinates of its own beyond the points' (a rotor's spin, a rolling disk's angle
  // about its axle, which no planar point or body carries): E of them, M = 2N + 3B + E - K_H - K_S.
  if (coordinates_before > 0 && n > coordinates_before && root["lagrangian"])
    d.lagrangian_coordinates = static_cast<int>(n - coordinates_before);
  else if (coordinates_before > 0 && n > coordinates_before)
    r.fail(coordinates,
           std::to_string(n) + " coordinates for " + std::to_string(particles.size()) + " particle(s)" +
               (bodies.size() > 0
                    ? " and " + std::to_string(bodies.size()) + " rigid bod" + (bodies.size() == 1 ? "y" : "ies")
                    : std::string()) +
               (dim == 2 ? " in the plane: at most 2N" + std::string(bodies.size() > 0 ? " + 3B" : "") + " = "
                         : " in space: at most 3N = ") +
               std::to_string(coordinates_before) +
               " (more only with a 'lagrangian' term whose own coordinates they are)");
  // Eliminated by the choice of coordinates (none counted for a Lagrangian given without particles): the notes'
  // count n = 2N - K_H in the plane, 3N - K_H in space, and 3 more coordinates per planar rigid body.
  d.holonomic_constraints =
      coordinates_before > 0 ? static_cast<int>(coordinates_before + d.lagrangian_coordinates - n) : 0;

  d.potential = root["potential"] ? r.expression(root["potential"], "potential", of_positions) : ex(0);
  // Any L(q, q') written directly (velocities as <coordinate>_dot), added to T - U of the particles: the notes'
  // non-uniqueness (L + dG/dt), velocity-dependent Lagrangians (a charge in a magnetic field), or all of L.
  if (root["lagrangian"])
  {
    GiNaC::symtab of_lagrangian = of_positions;
    for (const auto& s : d.qd)
      of_lagrangian[s.get_name()] = s;
    d.extra_lagrangian = r.expression(root["lagrangian"], "lagrangian", of_lagrangian);
  }

  std::vector<std::array<ex, 3>> forces(particles.size(), {ex(0), ex(0), ex(0)});
  std::vector<ex> direct(n, ex(0));
  if (inputs)
    for (std::size_t k = 0; k < inputs.size(); ++k)
    {
      const YAML::Node in = inputs[k];
      const std::string what = "input '" + d.inputs[k].get_name() + "'";
      if (in["generalized_force"] && !in["force"] && !in["particle"])
      {
        const YAML::Node g = in["generalized_force"];
        if (!g.IsSequence() || g.size() != n)
          r.fail(g, what + ": generalized_force must list " + std::to_string(n) + " components (one per coordinate)");
        for (std::size_t j = 0; j < n; ++j)
          direct[j] += r.expression(g[j], what + ": generalized_force[" + std::to_string(j) + "]", of_forces);
      }
      else if (in["particle"] && in["force"] && !in["generalized_force"])
      {
        const std::string particle = r.text(in["particle"], what + ": particle");
        const auto it = particle_index.find(particle);
        if (it == particle_index.end())
          r.fail(in["particle"], what + ": no particle is named '" + particle + "'");
        const YAML::Node fv = in["force"];
        if (!fv.IsSequence() || fv.size() != dim)
          r.fail(fv, what + ": force must be " +
                         (dim == 2 ? "[F_x, F_y] (world components in the notes' plane)"
                                   : "[F_x, F_y, F_z] (world components, e_y up)"));
        for (std::size_t c = 0; c < dim; ++c)
          forces[it->second][c] += r.expression(fv[c], what + ": force", of_forces);
      }
      else if (in["body"] && !in["particle"] && !in["generalized_force"] && (in["force"] || in["torque"]))
      {
        const std::string body = r.text(in["body"], what + ": body");
        const auto it = body_index.find(body);
        if (it == body_index.end())
          r.fail(in["body"], what + ": no body is named '" + body + "'");
        // A force at a point of the body (its own axes; default the centre of mass) and a torque about its centre.
        std::array<ex, 2> force{ex(0), ex(0)}, point{ex(0), ex(0)};
        ex torque = 0;
        if (in["force"])
        {
          const YAML::Node fv = in["force"];
          if (!fv.IsSequence() || fv.size() != 2)
            r.fail(fv, what + ": force must be [F_x, F_y] (world components in the notes' plane)");
          if (const YAML::Node given = in["point"])
          {
            if (!given.IsSequence() || given.size() != 2)
              r.fail(given, what + ": point must be [x, y] in the body's own axes, from its centre of mass");
            for (std::size_t c = 0; c < 2; ++c)
              point[c] = r.expression(given[c], what + ": point", of_parameters);
          }
          for (std::size_t c = 0; c < 2; ++c)
            force[c] = r.expression(fv[c], what + ": force", of_forces);
        }
        else if (in["point"])
          r.fail(in["point"], what + ": point goes with force (a torque acts about the centre of mass)");
        if (in["torque"])
          torque = r.expression(in["torque"], what + ": torque", of_forces);
        addBodyLoad(d, it->second, force, point, torque, direct);
      }
      else
        r.fail(in, what + " needs particle and force, body and force (at a point) or torque, or generalized_force");
    }

  // Holonomic constraints f_k(q) = 0 the coordinates keep (notes, "Lagrange multipliers"): each with its multiplier
  // lambda_<name>, entering equation j as lambda_k df_k/dq_j (L' = L + lambda^T f).
  if (const YAML::Node constraints = root["constraints"])
  {
    if (!constraints.IsSequence())
      r.fail(constraints, "constraints must be a list of {name, f, description, force_direction, force} (f(q) = 0)");
    for (std::size_t k = 0; k < constraints.size(); ++k)
    {
      const std::string what = "constraint " + std::to_string(k + 1);
      r.keys(constraints[k], what, {"name", "f", "description", "force_direction", "force"});
      for (const char* key : {"name", "f"})
        if (!constraints[k][key])
          r.fail(constraints[k], what + " has no " + key);
      const std::string name = r.name(constraints[k]["name"], what + ": name");
      claim(name, constraints[k]["name"]);
      claim("lambda_" + name, constraints[k]["name"]);
      GiNaC::symtab of_coordinates = of_parameters;
      for (const auto& s : d.q)
        of_coordinates[s.get_name()] = s;
      d.constraint_names.push_back(name);
      d.constraints.push_back(r.expression(constraints[k]["f"], "constraint '" + name + "': f", of_coordinates));
      d.multipliers.push_back(detail::makeSymbol("lambda_" + name));
      f.constraint_descriptions.push_back(
          constraints[k]["description"] ? r.text(constraints[k]["description"], what + ": description") : "");
      // The physical force it reports: G_k^T lambda_k along force_direction (default: the unit normal).
      std::vector<ex> direction;
      if (const YAML::Node given = constraints[k]["force_direction"])
      {
        if (!given.IsSequence() || given.size() != n)
          r.fail(given, "constraint '" + name + "': force_direction must list " + std::to_string(n) +
                            " components (one per coordinate)");
        for (std::size_t j = 0; j < n; ++j)
          direction.push_back(r.expression(
              given[j], "constraint '" + name + "': force_direction[" + std::to_string(j) + "]", of_coordinates));
      }
      d.constraint_force_directions.push_back(direction);
      f.constraint_force_descriptions.push_back(
          constraints[k]["force"] ? r.text(constraints[k]["force"], what + ": force") : "");
    }
    if (d.constraints.size() >= n)
      r.fail(constraints, std::to_string(d.constraints.size()) + " constraints on " + std::to_string(n) +
                              " coordinates leave no freedom: at most " + std::to_string(n - 1));
    d.formulation_kind = "constrained";
    d.holonomic_constraints += static_cast<int>(d.constraints.size());  // K_H counts the kept ones too
  }

  // Velocity (non-holonomic) constraints sum_j a_j(q, t) q_j' + a0(q, t) = 0 (notes' K_S): each with its multiplier
  // nu_<name>, entering equation j as nu_k a_kj (the Lagrange-d'Alembert principle).
  if (const YAML::Node velocity = root["velocity_constraints"])
  {
    if (!velocity.IsSequence())
      r.fail(velocity,
             "velocity_constraints must be a list of {name, coefficients, term, description, "
             "force_direction, force} (sum_j a_j q_j' + a0 = 0)");
    for (std::size_t k = 0; k < velocity.size(); ++k)
    {
      const YAML::Node c = velocity[k];
      const std::string what = "velocity constraint " + std::to_string(k + 1);
      r.keys(c, what, {"name", "coefficients", "term", "description", "force_direction", "force"});
      for (const char* key : {"name", "coefficients"})
        if (!c[key])
          r.fail(c, what + " has no " + key);
      const std::string name = r.name(c["name"], what + ": name");
      claim(name, c["name"]);
      claim("nu_" + name, c["name"]);
      const std::string of = "velocity constraint '" + name + "': ";
      // Functions of q, t and the parameters: a constraint linear in the velocities (a Pfaffian one).
      const auto list = [&](const YAML::Node& given, const std::string& key)
      {
        if (!given.IsSequence() || given.size() != n)
          r.fail(given, of + key + " must list " + std::to_string(n) + " components (one per coordinate)");
        std::vector<ex> out;
        for (std::size_t j = 0; j < n; ++j)
          out.push_back(r.expression(given[j], of + key + "[" + std::to_string(j) + "]", of_positions));
        return out;
      };
      d.velocity_constraint_names.push_back(name);
      d.velocity_constraint_coefficients.push_back(list(c["coefficients"], "coefficients"));
      d.velocity_constraint_terms.push_back(c["term"] ? r.expression(c["term"], of + "term", of_positions) : ex(0));
      d.velocity_multipliers.push_back(detail::makeSymbol("nu_" + name));
      d.velocity_constraint_force_directions.push_back(
          c["force_direction"] ? list(c["force_direction"], "force_direction") : std::vector<ex>());
      f.velocity_constraint_descriptions.push_back(c["description"] ? r.text(c["description"], what + ": description")
                                                                    : "");
      f.velocity_constraint_force_descriptions.push_back(c["force"] ? r.text(c["force"], what + ": force") : "");
    }
    if (d.constraints.size() + d.velocity_constraint_names.size() >= n)
      r.fail(velocity, std::to_string(d.constraints.size()) + " holonomic and " +
                           std::to_string(d.velocity_constraint_names.size()) + " velocity constraints on " +
                           std::to_string(n) + " coordinates leave no freedom of motion: at most " +
                           std::to_string(n - 1) + " in all");
    d.nonholonomic_constraints = static_cast<int>(d.velocity_constraint_names.size());
  }

  // Rods drawn between particles, or from the origin O (the node's frame_id): drawing only, no physics.
  if (const YAML::Node links = root["links"])
  {
    if (!links.IsSequence())
      r.fail(links, "links must be a list of [a, b] pairs of particle names (or origin)");
    for (std::size_t l = 0; l < links.size(); ++l)
    {
      const YAML::Node pair = links[l];
      if (!pair.IsSequence() || pair.size() != 2)
        r.fail(pair, "link " + std::to_string(l + 1) + " must be [a, b]: two particle names, or origin for O");
      std::array<std::string, 2> ends;
      for (int e = 0; e < 2; ++e)
      {
        const std::string name = r.text(pair[e], "link " + std::to_string(l + 1));
        if (particle_index.count(name) || body_index.count(name))
          ends[e] = name;
        else if (name != "origin")
          r.fail(pair[e], "link " + std::to_string(l + 1) + ": no particle is named '" + name +
                              "' (a link joins particles or bodies' centres, or one and origin)");
      }
      if (ends[0] == ends[1])
        r.fail(pair,
               "link " + std::to_string(l + 1) + " joins '" + (ends[0].empty() ? "origin" : ends[0]) + "' to itself");
      f.links.push_back(ends);
    }
  }

  f.initial_position = root["initial_position"] ? r.numbers(root["initial_position"], "initial_position", n)
                                                : std::vector<double>(n, 0.0);
  f.initial_velocity = root["initial_velocity"] ? r.numbers(root["initial_velocity"], "initial_velocity", n)
                                                : std::vector<double>(n, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    if (!(f.initial_position[j] >= f.domains[j][0] && f.initial_position[j] <= f.domains[j][1]))
      r.fail(root["initial_position"], "initial_position: " + d.q[j].get_name() + " is outside its domain");

  try
  {
    completeDerivation(d, masses, forces, options, direct);
  }
  catch (const std::invalid_argument&)  // an option's or the gauge's own message: not in the file
  {
    throw;
  }
  catch (const std::exception& e)
  {
    failLater(f, "deriving the equations of motion", e,
              [&](const ex& x)
              {
                (void)x.expand();
                for (const auto* group : {&d.q, &d.qd})
                  for (const auto& s : *group)
                    (void)x.diff(s).expand();
                (void)x.diff(timeSymbol()).expand();
              });
  }
  f.masses = masses;

  // The coordinates must determine the particles: M(q0) nonsingular (with the file's parameter values).
  GiNaC::exmap at;
  for (std::size_t i = 0; i < d.parameters.size(); ++i)
    at[d.parameters[i]] = f.parameter_values[i];
  for (std::size_t j = 0; j < n; ++j)
    at[d.q[j]] = f.initial_position[j];
  at[timeSymbol()] = 0;
  // A value at the initial state; one that cannot be computed there (a division by zero) named by its expression.
  const auto atInitialState = [&](const ex& e)
  {
    try
    {
      return GiNaC::evalf(e.subs(at));
    }
    catch (const std::exception& err)
    {
      failLater(
          f, "not defined at the initial state", err, [&](const ex& x) { (void)GiNaC::evalf(x.subs(at)); },
          r.place(root["initial_position"] ? root["initial_position"] : coordinates) + ": initial_position");
    }
  };
  const auto mass = d.massMatrix();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k)
    {
      const ex v = atInitialState(mass[j][k]);
      if (!GiNaC::is_a<GiNaC::numeric>(v))
        r.fail(root, "the mass matrix does not evaluate to numbers at the initial state");
      m(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv.minCoeff() > 1e-12 * sv.maxCoeff()))
    r.fail(coordinates,
           "the mass matrix is singular at the initial state: the coordinates do not determine the "
           "particles' positions and bodies' angles there (or a particle has no mass, or a body no inertia)");

  // A constrained initial state must lie on the constraints, its velocity along them: f(q0) = 0, G q0' = 0.
  for (std::size_t k = 0; k < d.constraints.size(); ++k)
  {
    const auto number = [&](const ex& e)
    {
      const ex v = atInitialState(e);
      return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double()
                                            : std::numeric_limits<double>::quiet_NaN();
    };
    double value = number(d.constraints[k]), rate = 0.0, scale = 0.0, rate_scale = 0.0;
    for (std::size_t j = 0; j < n; ++j)
    {
      const double g = number(d.constraints[k].diff(d.q[j]));
      rate += g * f.initial_velocity[j];
      scale += std::abs(g * f.initial_position[j]);
      rate_scale += std::abs(g * f.initial_velocity[j]);
    }
    const YAML::Node at_node = root["initial_position"] ? root["initial_position"] : root;
    std::ostringstream msg;
    if (!(std::abs(value) <= kInitialStateTolerance * std::max(1.0, scale)))
    {
      msg << "initial_position is off the constraint '" << d.constraint_names[k] << "': f = " << value
          << " (a constrained system starts on its constraints, f(q) = 0)";
      r.fail(at_node, msg.str());
    }
    if (!(std::abs(rate) <= kInitialStateTolerance * std::max(1.0, rate_scale)))
    {
      msg << "initial_velocity leaves the constraint '" << d.constraint_names[k] << "': df/dt = G q' = " << rate
          << " (a constrained system moves along its constraints, G q' = 0)";
      r.fail(root["initial_velocity"] ? root["initial_velocity"] : root, msg.str());
    }
  }
  if (!d.velocity_constraint_names.empty())
    checkVelocityConstraints(d, at, f.initial_position, f.initial_velocity, f.domains,
                             [&](std::size_t k, const std::string& what)
                             {
                               const YAML::Node list = root["velocity_constraints"];
                               r.fail(k < list.size() ? list[k] : list, what);
                             });
  return f;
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
    at[d.parameters[i]] = v;
  }
  return at;
}

// The bodies with their shapes' sizes at these parameter values.
std::vector<BodyInfo> bodyInfo(const SystemFile& f, const GiNaC::exmap& at)
{
  std::vector<BodyInfo> out = f.bodies;
  for (std::size_t b = 0; b < out.size(); ++b)
    for (std::size_t c = 0; c < 2; ++c)
    {
      const ex v = GiNaC::evalf(f.body_sizes[b][c].subs(at));
      out[b].size[c] = GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double() : 0.0;
    }
  return out;
}

std::shared_ptr<const CompiledModel> compileAtParameterValues(const SystemFile& f)
{
  const SymbolicDerivation& d = f.derivation;
  CompiledSystem c;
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
  // A tf frame at each particle's r_i(q): positions written as any functions of q are no joint chain.
  for (std::size_t i = 0; i < f.particles.size(); ++i)
    desc.frames.push_back(
        {f.particles[i].name, "", static_cast<int>(i), FrameInfo::kParticle, -1, {{0, 0, 0}}, {{0, 0, 0}}});
  // A body's frame at its centre of mass, turned by its angle.
  for (std::size_t b = 0; b < f.bodies.size(); ++b)
  {
    FrameInfo frame{f.bodies[b].name, "",         static_cast<int>(f.particles.size() + b), FrameInfo::kParticle, -1,
                    {{0, 0, 0}},      {{0, 0, 0}}};
    frame.body = static_cast<int>(b);
    desc.frames.push_back(frame);
  }

  const GiNaC::exmap at = parameterValues(f);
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
  for (std::size_t k = 0; k < d.velocity_constraint_names.size(); ++k)
    desc.velocity_constraints.push_back(
        {d.velocity_constraint_names[k], f.velocity_constraint_descriptions[k],
         !f.velocity_constraint_force_descriptions[k].empty()
             ? f.velocity_constraint_force_descriptions[k]
             : "nu |a|: the constraint's generalised force A^T nu along its unit normal a / |a| (a the coefficients)"});
  compilePrograms(d, at, c);
  return std::make_shared<const CompiledModel>(std::move(c));
}
}  // namespace

std::shared_ptr<const CompiledModel> compileSystemModel(const SystemFile& f)
{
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

Formulations makeToolFormulations(const std::string& system, ParameterSource& source)
{
  if (!isSystemFilePath(system))
    return makeFormulations(system, source);
  SystemFile f = readSystemFile(system);
  readParameterValues(f, source);
  return compileSystemFormulations(f);
}

std::shared_ptr<const Model> makeToolModel(const std::string& system, ParameterSource& source)
{
  if (!isSystemFilePath(system))
    return makeModel(system, source);
  SystemFile f = readSystemFile(system);
  readParameterValues(f, source);
  return compileSystemModel(f);
}

}  // namespace lagrangian_sim
