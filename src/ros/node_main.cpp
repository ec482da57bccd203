#include "lagrangian_sim/ros/node_main.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <regex>
#include <sstream>

#include <ros/ros.h>

#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/simulator_node.h"
#include "lagrangian_sim/symbolic/equation_text.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/symbolic/urdf_system_file.h"
#include "lagrangian_sim/built_in_systems/registry.h"

namespace lagrangian_sim
{
namespace
{
// The system of ~system_file, ~urdf_file or the URDF in the parameter ~robot_description names (exactly one of them),
// and what it came from, for the log.
SystemFile readSystemSource(ParameterReader& params, std::string& from)
{
  const std::string system_file = params.text("system_file", ""), urdf_file = params.text("urdf_file", ""),
                    description = params.text("robot_description", "");
  const int given = !system_file.empty() + !urdf_file.empty() + !description.empty();
  const std::string names = "'" + params.fullName("system_file") + "', '" + params.fullName("urdf_file") + "' or '" +
                            params.fullName("robot_description") + "'";
  if (given == 0)
    throw std::invalid_argument("one of the parameters " + names +
                                " is required: the path (or package:// URL) of a system file, such as "
                                "package://lagrangian_sim/system_files/double_pendulum.yaml; of a robot's URDF; or "
                                "the name of the parameter holding a URDF (robot_description)");
  if (given > 1)
    throw std::invalid_argument("parameters " + names + ": give one of them, not " + std::to_string(given));
  const std::string name = !system_file.empty() ? "system_file"
                           : !urdf_file.empty() ? "urdf_file"
                                                : "robot_description";
  try
  {
    if (!description.empty())
    {
      const std::string xml = params.textOutside(description);
      from = "the URDF in parameter '" + description + "'";
      return urdfSystemFile(readUrdf(xml, from), from, params.boolean("joint_limits", true));
    }
    from = !system_file.empty() ? system_file : urdf_file;
    if (!urdf_file.empty() && !isUrdfPath(urdf_file))
      throw std::invalid_argument(urdf_file +
                                  ": a URDF's name ends in .urdf (a xacro file is expanded first: "
                                  "xacro ROBOT.urdf.xacro > ROBOT.urdf)");
    if (isUrdfPath(from))
      return readUrdfSystemFile(from, params.boolean("joint_limits", true));
    return readSystemFile(from);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("parameter '" + params.fullName(name) + "': " + e.what());
  }
}
}  // namespace

SimulatorSetup readSimulatorSetup(ParameterReader& params, const std::string& system)
{
  SimulatorSetup setup;
  if (!system.empty())
  {
    setup.system = system;
    setup.make_models = [system](ParameterSource& source) { return makeFormulations(system, source); };
    setup.models = setup.make_models(params);
    setup.settings = readNodeSettings(params, *setup.models.minimal);
    // The symbolic equations of the active formulation (the same options as the simulation), in symbols.
    std::map<std::string, std::string> options;
    for (const OptionDescription& o : setup.models.minimal->description().options)
      options[o.name] = o.value;
    setup.settings.equations = LazyEquationText([system, options, formulation = setup.settings.formulation]
                                                { return deriveEquationText(system, options, formulation); });
    return setup;
  }
  const auto start = ros::WallTime::now();
  std::string from;
  const SystemFile file = readSystemSource(params, from);
  for (const std::string& warning : file.warnings)
    ROS_WARN("%s", warning.c_str());
  setup.system = file.derivation.system;
  setup.make_models = [file](ParameterSource& source)
  {
    SystemFile f = file;
    readParameterValues(f, source);
    return compileSystemFormulations(f);
  };
  setup.models = setup.make_models(params);
  setup.settings = readNodeSettings(params, *setup.models.minimal);
  setup.settings.equations = LazyEquationText([file] { return systemFileEquationText(file); });
  ROS_INFO("%s: %s read, derived and compiled in %.1f ms", setup.system.c_str(), from.c_str(),
           (ros::WallTime::now() - start).toSec() * 1e3);
  return setup;
}

void warnUnread(const ParameterReader& params, const std::string& system)
{
  for (const auto& unread : params.unread())
    ROS_WARN("parameter '%s' is not a parameter of %s and is ignored (a typo?)", unread.c_str(), system.c_str());
}

namespace
{
// ros::init under `name`, then the models and settings from the private parameters; a failure there is one
// ROS_FATAL and the exit status 1. Then the node runs.
int runNode(int argc, char** argv, const std::string& name, const std::string& system)
{
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  SimulatorSetup setup;
  try
  {
    ParameterReader params(private_nh);
    setup = readSimulatorSetup(params, system);
    warnUnread(params, setup.system);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return runSimulatorNode(nh, private_nh, setup.models, setup.settings, setup.make_models);
}
}  // namespace

int runSystemNode(int argc, char** argv, const std::string& system)
{
  return runNode(argc, argv, system, system);
}

int runSystemFileNode(int argc, char** argv)
{
  return runNode(argc, argv, "lagrangian_node", "");
}

}  // namespace lagrangian_sim
