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
#include "lagrangian_sim/built_in_systems/registry.h"

namespace lagrangian_sim
{
namespace
{
// ros::init under `name`, then `configure` builds the models and settings from the private parameters (and names
// the system for the typo warning); a failure there is one ROS_FATAL and the exit status 1. Then the node runs.
int runNode(int argc, char** argv, const std::string& name,
            const std::function<std::string(ParameterReader&, Formulations&, NodeSettings&, ModelFactory&)>& configure)
{
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  Formulations models;
  NodeSettings settings;
  ModelFactory make_models;
  try
  {
    ParameterReader params(private_nh);
    const std::string system = configure(params, models, settings, make_models);
    for (const auto& unread : params.unread())
      ROS_WARN("parameter '%s' is not a parameter of %s and is ignored (a typo?)", unread.c_str(), system.c_str());
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return runSimulatorNode(nh, private_nh, models, settings, make_models);
}
}  // namespace

int runSystemNode(int argc, char** argv, const std::string& system)
{
  return runNode(argc, argv, system,
                 [&](ParameterReader& params, Formulations& models, NodeSettings& settings, ModelFactory& make)
                 {
                   make = [system](ParameterSource& source) { return makeFormulations(system, source); };
                   models = make(params);
                   settings = readNodeSettings(params, *models.minimal);
                   // The symbolic equations of the active formulation (the same options as the simulation), in
                   // symbols.
                   const auto start = ros::WallTime::now();
                   std::map<std::string, std::string> options;
                   for (const OptionDescription& o : models.minimal->description().options)
                     options[o.name] = o.value;
                   settings.equations = deriveEquationText(system, options, settings.formulation);
                   ROS_DEBUG("%s: symbolic derivation took %.1f ms", system.c_str(),
                             (ros::WallTime::now() - start).toSec() * 1e3);
                   return system;
                 });
}

int runSystemFileNode(int argc, char** argv)
{
  return runNode(argc, argv, "lagrangian_node",
                 [](ParameterReader& params, Formulations& models, NodeSettings& settings, ModelFactory& make)
                 {
                   const std::string url = params.text("system_file", "");
                   if (url.empty())
                     throw std::invalid_argument("parameter '" + params.fullName("system_file") +
                                                 "' is required: the path (or package:// URL) of a system file, "
                                                 "such as package://lagrangian_sim/system_files/double_pendulum.yaml");
                   const auto start = ros::WallTime::now();
                   SystemFile file;
                   try
                   {
                     file = readSystemFile(url);
                   }
                   catch (const std::invalid_argument& e)
                   {
                     throw std::invalid_argument("parameter '" + params.fullName("system_file") + "': " + e.what());
                   }
                   make = [file](ParameterSource& source)
                   {
                     SystemFile f = file;
                     readParameterValues(f, source);
                     return compileSystemFormulations(f);
                   };
                   models = make(params);
                   settings = readNodeSettings(params, *models.minimal);
                   settings.equations = file.derivation.text();
                   ROS_INFO("%s: %s read, derived and compiled in %.1f ms", file.derivation.system.c_str(), url.c_str(),
                            (ros::WallTime::now() - start).toSec() * 1e3);
                   return file.derivation.system;
                 });
}

}  // namespace lagrangian_sim
