// robot_description: a URDF of a system, written from its definition (frames, joints, shapes) with its parameters, for
// robot_state_publisher and rviz's RobotModel display.
//
//   rosrun lagrangian_sim robot_description SYSTEM [--config FILE.yaml] [--root FRAME] [--prefix PREFIX]
//                                                  [--density RHO] [--param NAME=VALUE ...]
//                                                  [--option NAME=VALUE ...] [--spring-model MODEL]
//
// --config reads the physical parameters (and the spring pendulum's spring_model, and visual_density) from the yaml
// the node loads, so the URDF and the node agree; the node's other settings in it are ignored. --param overrides one
// (by its ROS parameter name or symbol, SI units; --option and --spring-model as in every tool). --root and --prefix
// give the node's frame_id and tf_prefix. The launch files run it with use_robot_state_publisher:=true. No ROS master
// is needed.
#include <cmath>
#include <iostream>
#include <optional>
#include <map>
#include <memory>
#include <utility>
#include <string>

#include <yaml-cpp/yaml.h>

#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/presentation/urdf_writer.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "system_arguments.h"

using namespace lagrangian_sim;

namespace
{
const char* const kUsage =
    "usage: robot_description SYSTEM [--config FILE.yaml] [--root FRAME] [--prefix PREFIX] [--density RHO]\n"
    "                         [--param NAME=VALUE ...] [--option NAME=VALUE ...] [--spring-model MODEL]\n"
    "  SYSTEM: cart_pendulum, spring_pendulum, atwood_machine, or a system file (FILE.yaml: a link per particle on a "
    "floating joint)\n";

struct Settings
{
  std::map<std::string, std::string> values;  // parameter or option name -> text, from --config then --param
  UrdfOptions urdf;
};

std::string describe(const std::string& system, const Settings& settings)
{
  const Formulations models = SystemArguments::formulationsWith(system, settings.values);  // validates them
  return robotDescription(*models.minimal, models.presentation, settings.urdf);
}

// The yaml's scalars that name a parameter or option of the system (the node's other settings are skipped).
void readConfig(const SystemDescription& description, const std::string& file, Settings& settings)
{
  const YAML::Node root = YAML::LoadFile(file);
  if (!root.IsMap())
    throw std::invalid_argument("config '" + file + "' is not a map of parameters");
  const auto take = [&](const std::string& name)
  {
    if (const YAML::Node n = root[name]; n && n.IsScalar())
      settings.values[name] = n.Scalar();
    else if (n)
      throw std::invalid_argument("config '" + file + "': '" + name + "' is not a single value");
  };
  for (const auto& p : description.parameters)
    take(p.name);
  for (const OptionDescription& o : description.options)
    take(o.name);
  if (const YAML::Node n = root["visual_density"])
    settings.urdf.visual_density = parseNumber("config '" + file + "': visual_density (kg/m^3)", n.Scalar());
}
}  // namespace

int main(int argc, char** argv)
{
  urdfAsSystem(argc, argv);
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")
  {
    std::cerr << kUsage;
    return argc < 2 ? 2 : 0;
  }
  try
  {
    const std::string system = argv[1];
    Settings settings;
    SystemArguments overrides;
    std::string config;
    std::optional<std::string> density;
    for (int i = 2; i < argc; ++i)
    {
      const std::string arg = argv[i];
      const auto value = [&]() -> std::string
      {
        if (i + 1 >= argc)
          throw std::invalid_argument(arg + " needs a value");
        return argv[++i];
      };
      if (overrides.take(argc, argv, i))
        continue;
      if (arg == "--config")
        config = value();
      else if (arg == "--root")
        settings.urdf.root = value();
      else if (arg == "--prefix")
        settings.urdf.prefix = value();
      else if (arg == "--density")
        density = value();
      else
        throw std::invalid_argument("unknown argument '" + arg + "'");
    }
    if (settings.urdf.root.empty() || settings.urdf.root.front() == '/')
      throw std::invalid_argument("--root '" + settings.urdf.root + "' must be a tf2 frame id without a leading '/'");
    while (!settings.urdf.prefix.empty() && settings.urdf.prefix.front() == '/')
      settings.urdf.prefix.erase(0, 1);
    while (!settings.urdf.prefix.empty() && settings.urdf.prefix.back() == '/')
      settings.urdf.prefix.pop_back();
    if (!config.empty())
    {
      DefaultParameters defaults;
      readConfig(makeToolModel(system, defaults)->description(), config, settings);
    }
    for (const auto& [name, text] : overrides.byName(system))
      settings.values[name] = text;
    if (density)
      settings.urdf.visual_density = parseNumber("--density (kg/m^3)", *density);
    const double rho = settings.urdf.visual_density;
    if (!inDomain(rho, ParameterDomain::kPositive))
      throw std::invalid_argument(std::string("visual_density must be ") + domainText(ParameterDomain::kPositive) +
                                  " (kg/m^3)");
    std::cout << describe(system, settings);
  }
  catch (const YAML::Exception& e)
  {
    std::cerr << "robot_description: " << e.what() << "\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "robot_description: " << e.what() << "\n" << kUsage;
    return 1;
  }
  return 0;
}
