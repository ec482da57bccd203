// system_info: what a built-in system's parameter table says, written out as the files that repeat it, so that
// the table stays the one place the defaults are written.
//
//   rosrun lagrangian_sim system_info SYSTEM --config   the default config/SYSTEM.yaml (values, symbols, units,
//                                                       domains and descriptions from the table); for a system
//                                                       file or a URDF (--urdf ROBOT.urdf) its parameters likewise
//   rosrun lagrangian_sim system_info --parameter-table  the table of every system's parameters, for
//                                                       docs/ros_interface.md
//   rosrun lagrangian_sim system_info --list            the built-in systems' names, one a line
//
// scripts/update_config writes both into the tree; the test generated_files fails when the committed ones differ.
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "tool_main.h"

using namespace lagrangian_sim;

namespace
{
const char* const kUsage =
    "usage: system_info SYSTEM --config | system_info --parameter-table | system_info --list\n"
    "  SYSTEM: cart_pendulum, spring_pendulum or atwood_machine, a system file FILE.yaml, or a robot's URDF\n"
    "          (--urdf ROBOT.urdf)\n";

SystemDescription describe(const std::string& system)
{
  DefaultParameters defaults;
  return makeToolModel(system, defaults)->description();
}

/// The shortest text that reads back as v, with a decimal point (1.0, 0.1, 9.81, -0.8).
std::string number(double v)
{
  std::ostringstream out;
  out.precision(15);
  out << v;
  std::string s = out.str();
  if (s.find_first_of(".eEn") == std::string::npos)
    s += ".0";
  return s;
}

std::string list(const std::vector<double>& values, const char* minus = "-")
{
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i)
  {
    std::string n = number(values[i]);
    if (n[0] == '-')
      n = minus + n.substr(1);
    out += (i ? ", " : "") + n;
  }
  return out + "]";
}

const char* domainSign(ParameterDomain domain, bool unicode)
{
  if (domain == ParameterDomain::kPositive)
    return "> 0";
  if (domain == ParameterDomain::kFinite)
    return "finite";
  return unicode ? "≥ 0" : ">= 0";
}

void config(const std::string& system, const SystemDescription& d, std::ostream& out)
{
  out << "# " << d.title << " (" << d.name << "): the node's physical parameters and initial state, loaded into its\n"
      << "# private namespace. Written by `rosrun lagrangian_sim system_info " << system << " --config` from the\n";
  if (isSystemFilePath(system))
    out << "# file " << system << ".\n";
  else
    out << "# parameter table in include/lagrangian_sim/built_in_systems/" << d.name << ".h (scripts/update_config).\n";
  out << "# Coordinates:";
  for (size_t j = 0; j < d.coordinates.size(); ++j)
    out << (j ? ";" : "") << " " << d.coordinates[j].name << " (" << d.coordinates[j].unit << "), "
        << d.coordinates[j].description;
  out << ".\n";
  for (const ParameterDescription& p : d.parameters)
    out << p.name << ": " << number(p.default_value) << "  # " << p.symbol << ", " << p.unit << ", "
        << domainSign(p.domain, false) << ": " << p.description << "\n";
  for (const OptionDescription& o : d.options)
    out << o.name << ": " << o.default_value << "  # " << o.allowed << ": " << o.description << "\n";
  std::string q, qd;
  for (size_t j = 0; j < d.coordinates.size(); ++j)
  {
    q += (j ? ", " : "") + d.coordinates[j].name + " (" + d.coordinates[j].unit + ")";
    qd += (j ? ", " : "") + d.coordinates[j].name + "' (" + d.coordinates[j].unit + "/s)";
  }
  out << "initial_position: " << list(d.default_position) << "  # [" << q << "]: " << d.default_state_description
      << "\n"
      << "initial_velocity: " << list(d.default_velocity) << "  # [" << qd << "]\n";
}

// The notes' symbols in the README's Unicode: theta -> θ, a time derivative as a combining dot, m/s^2 -> m/s².
std::string greek(const std::string& name)
{
  return name == "theta" ? "θ" : name;
}
std::string dotted(const std::string& name)
{
  return greek(name) + "\u0307";
}
std::string unicodeUnit(std::string unit)
{
  const size_t at = unit.find("^2");
  if (at != std::string::npos)
    unit.replace(at, 2, "²");
  return unit;
}
std::string backticks(std::string text)
{
  for (char& c : text)
    if (c == '\'')
      c = '`';
  return text;
}

void parameterTable(std::ostream& out)
{
  out << "| system | parameter | symbol | unit | default | allowed | what |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& system : BuiltInSystems::nameList())
  {
    const SystemDescription d = describe(system);
    bool first = true;
    const auto row = [&](const std::string& cells)
    {
      out << "| " << (first ? d.name : std::string()) << " | " << cells << " |\n";
      first = false;
    };
    for (const ParameterDescription& p : d.parameters)
      row("`" + p.name + "` | " + p.symbol + " | " + unicodeUnit(p.unit) + " | " + number(p.default_value) + " | " +
          domainSign(p.domain, true) + " | " + p.description);
    for (const OptionDescription& o : d.options)
      row("`" + o.name + "` | | | `" + o.default_value + "` | " + backticks(o.allowed) + " | " + o.description);
    std::string q, qd, units, vunits;
    for (size_t j = 0; j < d.coordinates.size(); ++j)
    {
      q += (j ? ", " : "") + greek(d.coordinates[j].name);
      qd += (j ? ", " : "") + dotted(d.coordinates[j].name);
      units += (j ? ", " : "") + d.coordinates[j].unit;
      vunits += (j ? ", " : "") + d.coordinates[j].unit + "/s";
    }
    const bool several = d.coordinates.size() > 1;
    row("`initial_position` | " + (several ? "(" + q + ")" : q) + " | " + units + " | " +
        list(d.default_position, "−") + " | | " + d.default_state_description);
    row("`initial_velocity` | " + (several ? "(" + qd + ")" : qd) + " | " + vunits + " | " +
        list(d.default_velocity, "−") + " | |");
  }
}
}  // namespace

int main(int argc, char** argv)
{
  urdfAsSystem(argc, argv);
  const std::vector<std::string> args(argv + 1, argv + argc);
  try
  {
    if (args.size() == 1 && args[0] == "--parameter-table")
      parameterTable(std::cout);
    else if (args.size() == 1 && args[0] == "--list")
      for (const std::string& name : BuiltInSystems::nameList())
        std::cout << name << "\n";
    else if (args.size() == 2 && args[1] == "--config")
      config(args[0], describe(args[0]), std::cout);
    else
    {
      std::cerr << kUsage;
      return args.size() == 1 && (args[0] == "--help" || args[0] == "-h") ? 0 : 2;
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "system_info: " << e.what() << "\n" << kUsage;
    return 1;
  }
  return 0;
}
