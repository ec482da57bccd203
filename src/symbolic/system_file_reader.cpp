#include "system_file_reader.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

namespace lagrangian_sim
{
using GiNaC::ex;

[[noreturn]] void failLater(const SystemFile& f, const std::string& stage, const std::exception& e,
                            const std::function<void(const ex&)>& probe, const std::string& fallback)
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

SystemFileReader::SystemFileReader(const std::string& text, const std::string& source, const SymbolicOptions& options)
    : options_(options), r_(source, f_.expressions), d_(f_.derivation)
{
  f_.source = source;
  try
  {
    root_ = YAML::Load(text);
  }
  catch (const YAML::ParserException& e)
  {
    std::ostringstream msg;
    msg << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": YAML syntax: " << e.msg;
    throw std::invalid_argument(msg.str());
  }
}

SystemFile SystemFileReader::read()
{
  readHeader();
  readParameters();
  if (root_["tree"])
    return readTreeFile();
  readCoordinates();
  makeSymbolTables();
  readInputNames();
  readParticles();
  readBodies();
  readPotential();
  readInputLoads();
  readConstraints();
  countCoordinates();
  readVelocityConstraints();
  readUnilateralConstraints();
  readLinks();
  readInitialState();
  derive();
  checkInitialState();
  return std::move(f_);
}

void SystemFileReader::readHeader()
{
  if (!root_.IsMap())
    r_.fail(root_, "a system file is a mapping with name, parameters, coordinates, particles, potential and inputs");
  if (root_["tree"])
  {
    // A tree's coordinates are its joints, its bodies its links and U their weight: the keys that say those
    // otherwise have no place beside it (nor, as yet, inputs and constraints).
    r_.keys(
        root_, "a system file with a tree",
        {"name", "description", "dimension", "parameters", "tree", "gravity", "initial_position", "initial_velocity"});
    if (!root_["name"])
      r_.fail(root_, "the key 'name' is missing");
  }
  else
    r_.keys(root_, "the system file",
            {"name", "description", "dimension", "parameters", "coordinates", "particles", "bodies", "potential",
             "inputs", "initial_position", "initial_velocity", "links", "lagrangian", "constraints",
             "velocity_constraints", "unilateral_constraints"});
  for (const char* required : {"name", "coordinates"})
    if (!root_[required] && !root_["tree"])
      r_.fail(root_, std::string("the key '") + required + "' is missing");
  if (!root_["particles"] && !root_["bodies"] && !root_["lagrangian"] && !root_["tree"])
    r_.fail(root_, "the key 'particles' is missing (or 'bodies', or give the Lagrangian itself as 'lagrangian')");
  d_.system = r_.name(root_["name"], "name");
  if (root_["dimension"])
  {
    const double dimension = r_.number(root_["dimension"], "dimension");
    if (dimension != 2.0 && dimension != 3.0)
      r_.fail(root_["dimension"], "dimension must be 2 (the notes' plane, the default) or 3 (space: world axes, z up)");
    d_.dimension = static_cast<int>(dimension);
  }
  dim_ = static_cast<std::size_t>(d_.dimension);
  components_ = dim_ == 2 ? "[x, y] (the notes' plane, e_y up)" : "[x, y, z] (world axes, e_z up)";
  f_.description = root_["description"] ? r_.text(root_["description"], "description") : "";
  d_.title = f_.description.empty() ? d_.system : f_.description;
}

void SystemFileReader::claim(const std::string& name, const YAML::Node& at)
{
  if (name == "t")
    r_.fail(at, "the name 't' is time, which positions, U, L and forces may use: name this something else");
  if (name == "I" || name == "Pi" || name == "Euler" || name == "Catalan")
    r_.fail(at, "the name '" + name +
                    "' is a constant in expressions (I the imaginary unit, Pi, Euler's and Catalan's constants): "
                    "name this something else");
  if (!names_.emplace(name, at).second)
    r_.fail(at, "the name '" + name + "' is used twice");
}

SystemFileReader::Parameter SystemFileReader::readParameter(const YAML::Node& key, const YAML::Node& value) const
{
  Parameter p;
  p.name = r_.name(key, "a parameter's name");
  const std::string what = "parameter '" + p.name + "'";
  p.symbol = p.name;
  if (value.IsMap())
  {
    r_.keys(value, what, {"value", "unit", "symbol", "min", "description"});
    if (!value["value"])
      r_.fail(value, what + " has no value");
    p.value = r_.number(value["value"], what + ": value");
    if (value["unit"])
      p.unit = r_.text(value["unit"], what + ": unit");
    if (value["symbol"])
      p.symbol = r_.name(value["symbol"], what + ": symbol");
    if (value["min"])
      p.min = r_.number(value["min"], what + ": min");
    if (value["description"])
      p.description = r_.text(value["description"], what + ": description");
  }
  else
    p.value = r_.number(value, what);
  if (p.value < p.min)
  {
    std::ostringstream msg;
    msg << what << " is " << p.value << ", below its min " << p.min;
    r_.fail(value, msg.str());
  }
  return p;
}

void SystemFileReader::readParameters()
{
  const YAML::Node parameters = root_["parameters"];
  if (!parameters)
    return;
  if (!parameters.IsMap())
    r_.fail(parameters, "parameters must be a mapping of name: value or name: {value, unit, ...}");
  for (const auto& kv : parameters)
  {
    const Parameter p = readParameter(kv.first, kv.second);
    claim(p.symbol, kv.first);
    parameters_.push_back(p);
  }
}

void SystemFileReader::readCoordinates()
{
  const YAML::Node coordinates = root_["coordinates"];
  if (!coordinates.IsSequence() || coordinates.size() == 0)
    r_.fail(coordinates, "coordinates must be a list of {name, unit, domain}");
  for (std::size_t j = 0; j < coordinates.size(); ++j)
  {
    const YAML::Node c = coordinates[j];
    const std::string what = YamlReader::entry(c, "coordinate", j);
    r_.keys(c, what, {"name", "unit", "domain", "stops", "description"});
    if (!c["name"])
      r_.fail(c, what + " has no name");
    const std::string name = r_.name(c["name"], what + ": name");
    f_.coordinates.push_back({name, c["unit"] ? r_.text(c["unit"], what + ": unit") : "",
                              c["description"] ? r_.text(c["description"], what) : ""});
    claim(name, c["name"]);
    claim(name + "_dot", c["name"]);
    std::array<double, 2> domain{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    if (const YAML::Node dn = c["domain"])
    {
      if (!dn.IsSequence() || dn.size() != 2)
        r_.fail(dn, "coordinate '" + name + "': domain must be [lo, hi]");
      domain = {r_.number(dn[0], "domain"), r_.number(dn[1], "domain")};
      if (!(domain[0] < domain[1]))
        r_.fail(dn, "coordinate '" + name + "': domain [lo, hi] needs lo < hi");
    }
    f_.domains.push_back(domain);
    stops_.push_back(c["stops"]);
    if (c["stops"] && !std::isfinite(domain[0]) && !std::isfinite(domain[1]))
      r_.fail(c["stops"], "coordinate '" + name + "': stops needs a domain [lo, hi] with a finite end to stop at");
    d_.q.push_back(detail::makeSymbol(name));
    d_.qd.push_back(detail::makeSymbol(name + "_dot"));
    d_.qdd.push_back(detail::makeSymbol(name + "_ddot"));
  }
  n_ = d_.q.size();
  direct_.assign(n_, ex(0));
}

void SystemFileReader::makeSymbolTables()
{
  for (const Parameter& p : parameters_)
  {
    d_.parameters.push_back(detail::makeSymbol(p.symbol));
    d_.parameter_units.push_back(p.unit);
    d_.parameter_names.push_back(p.name);
    f_.parameter_values.push_back(p.value);
    f_.parameters.push_back({p.name, p.symbol, p.unit, p.value,
                             p.min > 0.0    ? ParameterDomain::kPositive
                             : p.min == 0.0 ? ParameterDomain::kNonNegative
                                            : ParameterDomain::kFinite,
                             p.description, p.value});
    f_.parameter_mins.push_back(p.min);
    of_parameters_[p.symbol] = d_.parameters.back();
  }
  // Time t may enter everything but the masses and parameters: positions r_i(q, t) of a rheonomic system, U(q, t),
  // L(q, q', t), forces.
  of_positions_ = of_parameters_;
  of_positions_["t"] = timeSymbol();
  for (const auto& s : d_.q)
    of_positions_[s.get_name()] = s;
  of_forces_ = of_positions_;
  for (const auto& s : d_.qd)
    of_forces_[s.get_name()] = s;
}

void SystemFileReader::readInputNames()
{
  const YAML::Node inputs = root_["inputs"];
  if (!inputs)
    return;
  if (!inputs.IsSequence())
    r_.fail(inputs,
            "inputs must be a list of {name, particle, force}, {name, body, force, point}, {name, body, torque} "
            "or {name, generalized_force}");
  for (std::size_t k = 0; k < inputs.size(); ++k)
  {
    const std::string what = YamlReader::entry(inputs[k], "input", k);
    r_.keys(inputs[k], what,
            {"name", "particle", "body", "force", "point", "torque", "body_torque", "generalized_force", "unit",
             "description"});
    if (!inputs[k]["name"])
      r_.fail(inputs[k], what + " has no name");
    const std::string name = r_.name(inputs[k]["name"], what + ": name");
    claim(name, inputs[k]["name"]);
    d_.inputs.push_back(detail::makeSymbol(name));
    f_.inputs.push_back({name, inputs[k]["unit"] ? r_.text(inputs[k]["unit"], what + ": unit") : "",
                         inputs[k]["description"] ? r_.text(inputs[k]["description"], what + ": description") : ""});
    of_forces_[name] = d_.inputs.back();
  }
}

void SystemFileReader::readParticles()
{
  particles_ = root_["particles"] ? root_["particles"] : YAML::Node(YAML::NodeType::Sequence);
  if (!particles_.IsSequence() || (particles_.size() == 0 && !root_["bodies"] && !root_["lagrangian"]))
    r_.fail(particles_, "particles must be a list of {name, mass, position}");
  for (std::size_t i = 0; i < particles_.size(); ++i)
  {
    const YAML::Node particle = particles_[i];
    const std::string what = YamlReader::entry(particle, "particle", i);
    r_.keys(particle, what, {"name", "mass", "position", "description"});
    for (const char* key : {"name", "mass", "position"})
      if (!particle[key])
        r_.fail(particle, what + " has no " + key);
    const std::string name = r_.name(particle["name"], what + ": name");
    claim(name, particle["name"]);
    particle_index_[name] = i;
    d_.particle_names.push_back(name);
    f_.particles.push_back(
        {name, particle["description"] ? r_.text(particle["description"], what + ": description") : ""});
    masses_.push_back(r_.expression(particle["mass"], "particle '" + name + "': mass", of_parameters_));
    const YAML::Node position = particle["position"];
    if (!position.IsSequence() || position.size() != dim_)
      r_.fail(position, "particle '" + name + "': position must be " + components_);
    std::array<ex, 3> ri{ex(0), ex(0), ex(0)};
    for (std::size_t c = 0; c < dim_; ++c)
      ri[c] = r_.expression(position[c], "particle '" + name + "': position " + std::string(1, char('x' + c)),
                            of_positions_);
    d_.positions.push_back(ri);
  }
  d_.particles = static_cast<int>(particles_.size());
  forces_.assign(particles_.size(), {ex(0), ex(0), ex(0)});
}

void SystemFileReader::countCoordinates()
{
  // A point carries 2 coordinates in the plane and 3 in space, a rigid body 3 in the plane and 6 in space.
  const std::size_t per_body = dim_ == 2 ? 3 : 6;
  const std::size_t points = dim_ * particles_.size() + per_body * bodies_.size();
  const std::size_t kept = d_.constraints.size(), excess = points > 0 && n_ > points ? n_ - points : 0;
  // E coordinates beyond the points': a `lagrangian` term's own (a rotor's spin, a rolling disk's angle about its
  // axle, which no planar point or body carries), or redundant ones that kept constraints tie (a unit quaternion's
  // four for an orientation's three, with its norm kept): M = 2N + 3B + E - K_H - K_S.
  if (excess > 0 && !root_["lagrangian"] && excess > kept)
  {
    const std::string bodies = bodies_.size() == 0 ? std::string()
                                                   : " and " + std::to_string(bodies_.size()) + " rigid bod" +
                                                         (bodies_.size() == 1 ? "y" : "ies");
    const std::string count = dim_ == 2 ? " in the plane: at most 2N" + std::string(bodies_.size() > 0 ? " + 3B" : "")
                                        : " in space: at most 3N" + std::string(bodies_.size() > 0 ? " + 6B" : "");
    r_.fail(root_["coordinates"],
            std::to_string(n_) + " coordinates for " + std::to_string(particles_.size()) + " particle(s)" + bodies +
                count + " = " + std::to_string(points) +
                " (more only with a 'lagrangian' term whose own coordinates they are, or as many more as kept "
                "constraints tie)");
  }
  d_.lagrangian_coordinates = static_cast<int>(excess);
  // K_H: those eliminated by the choice of coordinates (none counted for a Lagrangian given without particles), the
  // notes' count n = 2N + 3B + E - K_H in the plane, 3N + 6B + E - K_H in space, and those kept.
  d_.holonomic_constraints = static_cast<int>((points > 0 ? points + excess - n_ : 0) + kept);
}

void SystemFileReader::readPotential()
{
  d_.potential = root_["potential"] ? r_.expression(root_["potential"], "potential", of_positions_) : ex(0);
  // Any L(q, q') written directly (velocities as <coordinate>_dot), added to T - U of the particles: the notes'
  // non-uniqueness (L + dG/dt), velocity-dependent Lagrangians (a charge in a magnetic field), or all of L.
  if (root_["lagrangian"])
  {
    GiNaC::symtab of_lagrangian = of_positions_;
    for (const auto& s : d_.qd)
      of_lagrangian[s.get_name()] = s;
    d_.extra_lagrangian = r_.expression(root_["lagrangian"], "lagrangian", of_lagrangian);
  }
}

void SystemFileReader::readInputLoads()
{
  const YAML::Node inputs = root_["inputs"];
  if (!inputs)
    return;
  for (std::size_t k = 0; k < inputs.size(); ++k)
  {
    const YAML::Node in = inputs[k];
    const std::string what = "input '" + d_.inputs[k].get_name() + "'";
    if (in["generalized_force"] && !in["force"] && !in["particle"])
    {
      const YAML::Node g = in["generalized_force"];
      if (!g.IsSequence() || g.size() != n_)
        r_.fail(g, what + ": generalized_force must list " + std::to_string(n_) + " components (one per coordinate)");
      for (std::size_t j = 0; j < n_; ++j)
        direct_[j] += r_.expression(g[j], what + ": generalized_force[" + std::to_string(j) + "]", of_forces_);
    }
    else if (in["particle"] && in["force"] && !in["generalized_force"])
    {
      const std::string particle = r_.text(in["particle"], what + ": particle");
      const auto it = particle_index_.find(particle);
      if (it == particle_index_.end())
        r_.fail(in["particle"], what + ": no particle is named '" + particle + "'");
      const YAML::Node fv = in["force"];
      if (!fv.IsSequence() || fv.size() != dim_)
        r_.fail(fv, what + ": force must be " +
                        (dim_ == 2 ? "[F_x, F_y] (world components in the notes' plane)"
                                   : "[F_x, F_y, F_z] (world components, e_z up)"));
      for (std::size_t c = 0; c < dim_; ++c)
        forces_[it->second][c] += r_.expression(fv[c], what + ": force", of_forces_);
    }
    else if (in["body"] && !in["particle"] && !in["generalized_force"] &&
             (in["force"] || in["torque"] || in["body_torque"]))
      readBodyLoad(in, what);
    else
      r_.fail(in, what + " needs particle and force, body and force (at a point) or torque, or generalized_force");
  }
}

void SystemFileReader::readConstraints()
{
  // Holonomic constraints f_k(q) = 0 the coordinates keep (notes, "Lagrange multipliers"): each with its multiplier
  // lambda_<name>, entering equation j as lambda_k df_k/dq_j (L' = L + lambda^T f).
  const YAML::Node constraints = root_["constraints"];
  if (!constraints)
    return;
  if (!constraints.IsSequence())
    r_.fail(constraints, "constraints must be a list of {name, f, description, force_direction, force} (f(q) = 0)");
  GiNaC::symtab of_coordinates = of_parameters_;
  for (const auto& s : d_.q)
    of_coordinates[s.get_name()] = s;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    const YAML::Node c = constraints[k];
    const std::string what = YamlReader::entry(c, "constraint", k);
    r_.keys(c, what, {"name", "f", "description", "force_direction", "force"});
    for (const char* key : {"name", "f"})
      if (!c[key])
        r_.fail(c, what + " has no " + key);
    const std::string name = r_.name(c["name"], what + ": name");
    claim(name, c["name"]);
    claim("lambda_" + name, c["name"]);
    d_.constraint_names.push_back(name);
    d_.constraints.push_back(r_.expression(c["f"], "constraint '" + name + "': f", of_coordinates));
    d_.multipliers.push_back(detail::makeSymbol("lambda_" + name));
    f_.constraint_descriptions.push_back(c["description"] ? r_.text(c["description"], what + ": description") : "");
    d_.constraint_force_directions.push_back(forceDirection(c, "constraint '" + name + "'", of_coordinates));
    f_.constraint_force_descriptions.push_back(c["force"] ? r_.text(c["force"], what + ": force") : "");
  }
  if (d_.constraints.size() >= n_)
    r_.fail(constraints, std::to_string(d_.constraints.size()) + " constraints on " + std::to_string(n_) +
                             " coordinates leave no freedom: at most " + std::to_string(n_ - 1));
  d_.formulation_kind = "constrained";
}

void SystemFileReader::readUnilateralConstraints()
{
  // One-sided constraints f_k(q) >= 0 (a floor, a wall, a slack rope, a joint's limit): held like a holonomic
  // constraint while in contact, released when its multiplier would pull, and met with an impact of restitution
  // e_k (0 to 1: 1 elastic, 0 plastic; a number or an expression in the parameters) when f_k reaches 0 from above.
  readStops();
  const YAML::Node list = root_["unilateral_constraints"];
  if (!list)
    return;
  if (!list.IsSequence())
    r_.fail(list,
            "unilateral_constraints must be a list of {name, f, restitution, description, force_direction, force} "
            "(f(q) >= 0)");
  GiNaC::symtab of_coordinates = of_parameters_;
  for (const auto& s : d_.q)
    of_coordinates[s.get_name()] = s;
  for (std::size_t k = 0; k < list.size(); ++k)
  {
    const YAML::Node c = list[k];
    const std::string what = YamlReader::entry(c, "unilateral constraint", k);
    r_.keys(c, what, {"name", "f", "restitution", "description", "force_direction", "force"});
    for (const char* key : {"name", "f"})
      if (!c[key])
        r_.fail(c, what + " has no " + key);
    const std::string name = r_.name(c["name"], what + ": name");
    claim(name, c["name"]);
    d_.unilateral_names.push_back(name);
    d_.unilateral_constraints.push_back(
        r_.expression(c["f"], "unilateral constraint '" + name + "': f", of_coordinates));
    d_.restitutions.push_back(
        c["restitution"]
            ? r_.expression(c["restitution"], "unilateral constraint '" + name + "': restitution", of_parameters_)
            : GiNaC::ex(0));
    f_.unilateral_descriptions.push_back(c["description"] ? r_.text(c["description"], what + ": description") : "");
    d_.unilateral_force_directions.push_back(forceDirection(c, "unilateral constraint '" + name + "'", of_coordinates));
    f_.unilateral_force_descriptions.push_back(c["force"] ? r_.text(c["force"], what + ": force") : "");
  }
}

std::vector<ex> SystemFileReader::forceDirection(const YAML::Node& c, const std::string& what,
                                                 const GiNaC::symtab& of_coordinates)
{
  // The physical force a constraint reports: G_k^T lambda_k along force_direction (none: the unit normal).
  std::vector<ex> direction;
  if (const YAML::Node given = c["force_direction"])
  {
    if (!given.IsSequence() || given.size() != n_)
      r_.fail(given, what + ": force_direction must list " + std::to_string(n_) + " components (one per coordinate)");
    for (std::size_t j = 0; j < n_; ++j)
      direction.push_back(
          r_.expression(given[j], what + ": force_direction[" + std::to_string(j) + "]", of_coordinates));
  }
  return direction;
}

void SystemFileReader::readStops()
{
  // A coordinate whose domain's ends are stops (a mass reaching the pulley, a slider at the end of its rail): each
  // finite end the one-sided constraint <name>_lower (q - lo >= 0) or <name>_upper (hi - q >= 0), met with the
  // restitution `stops` gives. The constraints then keep the coordinate in its domain, which the domain's own check
  // no longer does once the initial state is judged (readInitialState): the root finding meets an end to within its
  // tolerance, not on the exact side of it.
  for (std::size_t j = 0; j < stops_.size(); ++j)
  {
    if (!stops_[j])
      continue;
    const std::string name = d_.q[j].get_name();
    const GiNaC::ex restitution = r_.expression(
        stops_[j], "coordinate '" + name + "': stops (the restitution at its domain's ends)", of_parameters_);
    const std::string unit = f_.coordinates[j].unit.empty() ? "" : " " + f_.coordinates[j].unit;
    for (const bool lower : {true, false})
    {
      const double end = f_.domains[j][lower ? 0 : 1];
      if (!std::isfinite(end))
        continue;
      const std::string constraint = name + (lower ? "_lower" : "_upper");
      claim(constraint, stops_[j]);
      d_.unilateral_names.push_back(constraint);
      d_.unilateral_constraints.push_back(lower ? d_.q[j] - end : end - d_.q[j]);
      d_.restitutions.push_back(restitution);
      std::ostringstream text;
      text << "the " << (lower ? "lower" : "upper") << " end of " << name << "'s domain, " << end << unit;
      f_.unilateral_descriptions.push_back(text.str());
      d_.unilateral_force_directions.emplace_back();
      f_.unilateral_force_descriptions.push_back("");
    }
  }
}

void SystemFileReader::readVelocityConstraints()
{
  // Velocity (non-holonomic) constraints sum_j a_j(q, t) q_j' + a0(q, t) = 0 (notes' K_S): each with its multiplier
  // nu_<name>, entering equation j as nu_k a_kj (the Lagrange-d'Alembert principle).
  const YAML::Node velocity = root_["velocity_constraints"];
  if (!velocity)
    return;
  if (!velocity.IsSequence())
    r_.fail(velocity,
            "velocity_constraints must be a list of {name, coefficients, term, description, "
            "force_direction, force} (sum_j a_j q_j' + a0 = 0)");
  for (std::size_t k = 0; k < velocity.size(); ++k)
  {
    const YAML::Node c = velocity[k];
    const std::string what = YamlReader::entry(c, "velocity constraint", k);
    r_.keys(c, what, {"name", "coefficients", "term", "description", "force_direction", "force"});
    for (const char* key : {"name", "coefficients"})
      if (!c[key])
        r_.fail(c, what + " has no " + key);
    const std::string name = r_.name(c["name"], what + ": name");
    claim(name, c["name"]);
    claim("nu_" + name, c["name"]);
    const std::string of = "velocity constraint '" + name + "': ";
    // Functions of q, t and the parameters: a constraint linear in the velocities (a Pfaffian one).
    const auto list = [&](const YAML::Node& given, const std::string& key)
    {
      if (!given.IsSequence() || given.size() != n_)
        r_.fail(given, of + key + " must list " + std::to_string(n_) + " components (one per coordinate)");
      std::vector<ex> out;
      for (std::size_t j = 0; j < n_; ++j)
        out.push_back(r_.expression(given[j], of + key + "[" + std::to_string(j) + "]", of_positions_));
      return out;
    };
    d_.velocity_constraint_names.push_back(name);
    d_.velocity_constraint_coefficients.push_back(list(c["coefficients"], "coefficients"));
    d_.velocity_constraint_terms.push_back(c["term"] ? r_.expression(c["term"], of + "term", of_positions_) : ex(0));
    d_.velocity_multipliers.push_back(detail::makeSymbol("nu_" + name));
    d_.velocity_constraint_force_directions.push_back(
        c["force_direction"] ? list(c["force_direction"], "force_direction") : std::vector<ex>());
    f_.velocity_constraint_descriptions.push_back(c["description"] ? r_.text(c["description"], what + ": description")
                                                                   : "");
    f_.velocity_constraint_force_descriptions.push_back(c["force"] ? r_.text(c["force"], what + ": force") : "");
  }
  if (d_.constraints.size() + d_.velocity_constraint_names.size() >= n_)
    r_.fail(velocity, std::to_string(d_.constraints.size()) + " holonomic and " +
                          std::to_string(d_.velocity_constraint_names.size()) + " velocity constraints on " +
                          std::to_string(n_) + " coordinates leave no freedom of motion: at most " +
                          std::to_string(n_ - 1) + " in all");
  d_.nonholonomic_constraints = static_cast<int>(d_.velocity_constraint_names.size());
}

void SystemFileReader::readLinks()
{
  // Rods drawn between particles, or from the origin O (the node's frame_id): drawing only, no physics.
  const YAML::Node links = root_["links"];
  if (!links)
    return;
  if (!links.IsSequence())
    r_.fail(links, "links must be a list of [a, b] pairs of particle names (or origin)");
  for (std::size_t l = 0; l < links.size(); ++l)
  {
    const YAML::Node pair = links[l];
    const std::string what = "link " + std::to_string(l + 1);
    if (!pair.IsSequence() || pair.size() != 2)
      r_.fail(pair, what + " must be [a, b]: two particle names, or origin for O");
    std::array<std::string, 2> ends;
    for (int e = 0; e < 2; ++e)
    {
      const std::string name = r_.text(pair[e], what);
      if (particle_index_.count(name) || body_index_.count(name))
        ends[e] = name;
      else if (name != "origin")
        r_.fail(pair[e], what + ": no particle is named '" + name +
                             "' (a link joins particles or bodies' centres, or one and origin)");
    }
    if (ends[0] == ends[1])
      r_.fail(pair, what + " joins '" + (ends[0].empty() ? "origin" : ends[0]) + "' to itself");
    f_.links.push_back(ends);
  }
}

void SystemFileReader::readInitialState()
{
  f_.initial_position = root_["initial_position"] ? r_.numbers(root_["initial_position"], "initial_position", n_)
                                                  : std::vector<double>(n_, 0.0);
  f_.initial_velocity = root_["initial_velocity"] ? r_.numbers(root_["initial_velocity"], "initial_velocity", n_)
                                                  : std::vector<double>(n_, 0.0);
  for (std::size_t j = 0; j < n_; ++j)
    if (!(f_.initial_position[j] >= f_.domains[j][0] && f_.initial_position[j] <= f_.domains[j][1]))
      r_.fail(root_["initial_position"], "initial_position: " + d_.q[j].get_name() + " is outside its domain");
  for (std::size_t j = 0; j < stops_.size(); ++j)  // from here on a stopped coordinate's domain is its constraints'
    if (stops_[j])
      f_.domains[j] = {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}

void SystemFileReader::derive()
{
  try
  {
    completeDerivation(d_, masses_, forces_, options_, direct_);
  }
  catch (const std::invalid_argument&)  // an option's or the gauge's own message: not in the file
  {
    throw;
  }
  catch (const std::exception& e)
  {
    failLater(f_, "deriving the equations of motion", e,
              [&](const ex& x)
              {
                (void)x.expand();
                for (const auto* group : {&d_.q, &d_.qd})
                  for (const auto& s : *group)
                    (void)x.diff(s).expand();
                (void)x.diff(timeSymbol()).expand();
              });
  }
  f_.masses = masses_;
}

GiNaC::exmap SystemFileReader::initialValues() const
{
  GiNaC::exmap at;
  for (std::size_t i = 0; i < d_.parameters.size(); ++i)
    at[d_.parameters[i]] = f_.parameter_values[i];
  for (std::size_t j = 0; j < n_; ++j)
    at[d_.q[j]] = f_.initial_position[j];
  at[timeSymbol()] = 0;
  return at;
}

ex SystemFileReader::atInitialState(const ex& e, const GiNaC::exmap& at) const
{
  // A value that cannot be computed there (a division by zero) is named by its expression.
  try
  {
    return GiNaC::evalf(e.subs(at));
  }
  catch (const std::exception& err)
  {
    failLater(
        f_, "not defined at the initial state", err, [&](const ex& x) { (void)GiNaC::evalf(x.subs(at)); },
        r_.place(root_["initial_position"] ? root_["initial_position"] : root_["coordinates"]) + ": initial_position");
  }
}

void SystemFileReader::checkMassMatrix(const GiNaC::exmap& at) const
{
  const auto mass = d_.massMatrix();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n_), static_cast<Eigen::Index>(n_));
  for (std::size_t j = 0; j < n_; ++j)
    for (std::size_t k = 0; k < n_; ++k)
    {
      const ex v = atInitialState(mass[j][k], at);
      if (!GiNaC::is_a<GiNaC::numeric>(v))
        r_.fail(root_, "the mass matrix does not evaluate to numbers at the initial state");
      m(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv.minCoeff() > 1e-12 * sv.maxCoeff()))
    r_.fail(root_["coordinates"] ? root_["coordinates"] : root_["tree"],
            "the mass matrix is singular at the initial state: the coordinates do not determine the "
            "particles' positions and bodies' orientations there (or a particle has no mass, or a body no inertia)");
}

void SystemFileReader::checkConstraintsAtStart(const GiNaC::exmap& at) const
{
  // A constrained initial state must lie on the constraints, its velocity along them: f(q0) = 0, G q0' = 0.
  const auto number = [&](const ex& e)
  {
    const ex v = atInitialState(e, at);
    return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).to_double()
                                          : std::numeric_limits<double>::quiet_NaN();
  };
  for (std::size_t k = 0; k < d_.constraints.size(); ++k)
  {
    double value = number(d_.constraints[k]), rate = 0.0, scale = 0.0, rate_scale = 0.0;
    for (std::size_t j = 0; j < n_; ++j)
    {
      const double g = number(d_.constraints[k].diff(d_.q[j]));
      rate += g * f_.initial_velocity[j];
      scale += std::abs(g * f_.initial_position[j]);
      rate_scale += std::abs(g * f_.initial_velocity[j]);
    }
    std::ostringstream msg;
    if (!(std::abs(value) <= kInitialStateTolerance * std::max(1.0, scale)))
    {
      msg << "initial_position is off the constraint '" << d_.constraint_names[k] << "': f = " << value
          << " (a constrained system starts on its constraints, f(q) = 0)";
      r_.fail(root_["initial_position"] ? root_["initial_position"] : root_, msg.str());
    }
    if (!(std::abs(rate) <= kInitialStateTolerance * std::max(1.0, rate_scale)))
    {
      msg << "initial_velocity leaves the constraint '" << d_.constraint_names[k] << "': df/dt = G q' = " << rate
          << " (a constrained system moves along its constraints, G q' = 0)";
      r_.fail(root_["initial_velocity"] ? root_["initial_velocity"] : root_, msg.str());
    }
  }
}

void SystemFileReader::checkInitialState()
{
  const GiNaC::exmap at = initialValues();
  checkBodyInertias(at);
  checkMassMatrix(at);
  checkConstraintsAtStart(at);
  if (!d_.velocity_constraint_names.empty())
    checkVelocityConstraints(d_, at, f_.initial_position, f_.initial_velocity, f_.domains,
                             [&](std::size_t k, const std::string& what)
                             {
                               const YAML::Node list = root_["velocity_constraints"];
                               r_.fail(k < list.size() ? list[k] : list, what);
                             });
}

}  // namespace lagrangian_sim
