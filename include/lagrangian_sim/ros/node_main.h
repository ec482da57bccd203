// The whole main() of a built-in system's node, so that each node's source is one line.
#pragma once

#include <string>

#include "lagrangian_sim/ros/node_settings.h"
#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/simulator_node.h"

namespace lagrangian_sim
{
/// What a simulator starts from: its models, its settings and how to rebuild the models (reconfiguration).
struct SimulatorSetup
{
  std::string system;  ///< its name, for messages
  Formulations models;
  NodeSettings settings;
  ModelFactory make_models;
};

/// The built-in system `system` (its physical parameters and options from the private namespace, defaults from its
/// tables, with its symbolic equations), or, with `system` empty, the system described by the file in ~system_file
/// (a path, or package://<package>/<path>), read, validated, derived and compiled once, its parameters overridable
/// by name; then the node's settings. Throws std::invalid_argument naming the bad parameter.
SimulatorSetup readSimulatorSetup(ParameterReader& params, const std::string& system);

/// Warns of the private parameters nobody read (typos), naming the system.
void warnUnread(const ParameterReader& params, const std::string& system);

/// ros::init under the system's name; the system's physical parameters and options from the private namespace
/// (defaults from its tables, through the registry), the node's own settings, the printed equations of the active
/// formulation (derived once, in symbols, by the symbolic library); then the node runs until shutdown. A bad
/// parameter ends in one ROS_FATAL naming it and the exit status 1.
int runSystemNode(int argc, char** argv, const std::string& system);

/// The generic node, lagrangian_node: the system described by the file in ~system_file (a path, or
/// package://<package>/<path> resolved along ROS_PACKAGE_PATH and CMAKE_PREFIX_PATH), read, validated, derived and
/// compiled once (compileSystemModel); the file's parameters overridable as private parameters by name; then the
/// same node as the built-in systems'. A bad file or parameter ends in one ROS_FATAL and the exit status 1.
int runSystemFileNode(int argc, char** argv);

}  // namespace lagrangian_sim
