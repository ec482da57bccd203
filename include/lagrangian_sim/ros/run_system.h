// The whole main() of a system's node: read the system's physical parameters and options from its definition's
// tables, build the engine, read the common settings, run. A bad parameter ends in one ROS_FATAL naming it and a
// non-zero exit status. The printed equations come from the symbolic library as text (equation_text.h): no GiNaC
// header on the ROS side.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <ros/ros.h>

#include "lagrangian_sim/lagrangian_engine.h"
#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/simulator_node.h"
#include "lagrangian_sim/symbolic/equation_text.h"
#include "lagrangian_sim/system.h"

namespace lagrangian_sim
{
/// The system's engine, with its physical parameters and options read from the private namespace (defaults from its
/// definition's tables). Throws std::invalid_argument naming a bad parameter.
template <class System>
std::shared_ptr<const Model> readModel(ParameterReader& params)
{
  System system;
  for (const auto& spec : System::parameters())
    system.*(spec.member) = params.number(spec.name, spec.default_value, spec.unit);
  if constexpr (HasOptions<System>::value)
    for (const auto& option : System::options())
      option.set(system, params.text(option.name, option.default_value));
  return std::make_shared<LagrangianEngine<System>>(system);  // validates every physical parameter
}

/// SystemT is the definition's template (CartPendulum, ...): the node integrates SystemT<double>; the printed equations
/// are derived once, at start, from the same definition in symbols.
template <template <class> class SystemT>
int runSystemNode(int argc, char** argv)
{
  using System = SystemT<double>;
  ros::init(argc, argv, System::kName);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  std::shared_ptr<const Model> model;
  NodeSettings settings;
  try
  {
    ParameterReader params(private_nh);
    model = readModel<System>(params);
    settings = readNodeSettings(params, *model);
    for (const auto& name : params.unread())
      ROS_WARN("parameter '%s' is not a parameter of %s and is ignored (a typo?)", name.c_str(), System::kName);
    // The symbolic equations of the active formulation (the same options as the simulation), in symbols.
    const auto start = ros::WallTime::now();
    std::map<std::string, std::string> options(model->description().options.begin(),
                                               model->description().options.end());
    settings.equations = deriveEquationText(System::kName, options);
    ROS_DEBUG("%s: symbolic derivation took %.1f ms", System::kName, (ros::WallTime::now() - start).toSec() * 1e3);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return runSimulatorNode(nh, private_nh, model, settings);
}

}  // namespace lagrangian_sim
