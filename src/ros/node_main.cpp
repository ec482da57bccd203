#include "lagrangian_sim/ros/node_main.h"

#include <map>
#include <memory>

#include <ros/ros.h>

#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/simulator_node.h"
#include "lagrangian_sim/symbolic/equation_text.h"
#include "lagrangian_sim/systems/registry.h"

namespace lagrangian_sim
{
int runSystemNode(int argc, char** argv, const std::string& system)
{
  ros::init(argc, argv, system);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  Formulations models;
  NodeSettings settings;
  try
  {
    ParameterReader params(private_nh);
    models = makeFormulations(system, params);
    settings = readNodeSettings(params, *models.minimal);
    for (const auto& name : params.unread())
      ROS_WARN("parameter '%s' is not a parameter of %s and is ignored (a typo?)", name.c_str(), system.c_str());
    // The symbolic equations of the active formulation (the same options as the simulation), in symbols.
    const auto start = ros::WallTime::now();
    std::map<std::string, std::string> options;
    for (const OptionDescription& o : models.minimal->description().options)
      options[o.name] = o.value;
    settings.equations = deriveEquationText(system, options, settings.formulation);
    ROS_DEBUG("%s: symbolic derivation took %.1f ms", system.c_str(), (ros::WallTime::now() - start).toSec() * 1e3);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return runSimulatorNode(nh, private_nh, models, settings);
}

}  // namespace lagrangian_sim
