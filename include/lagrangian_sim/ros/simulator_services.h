// The node's seven services, on the simulation and the run control they are given (and share with the loop, under
// the StateGuard): get_energy, get_equations, reset, set_state, pause, find_equilibrium, linearize. A service is one
// handler here and one line in the constructor.
#pragma once

#include <functional>
#include <vector>

#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>

#include "lagrangian_sim/FindEquilibrium.h"
#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/Linearize.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/ros/node_settings.h"
#include "lagrangian_sim/ros/run_control.h"
#include "lagrangian_sim/ros/state_guard.h"
#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
class SimulatorServices
{
public:
  /// stamp: the stamp of a sample taken now (wall or simulated time). on_reset: what the node's other parts forget
  /// on a reset (held inputs, trails, the step count), called with the guard held.
  SimulatorServices(ros::NodeHandle& nh, Simulation& sim, StateGuard& guard, RunControl& run,
                    const NodeSettings& settings, std::function<ros::Time()> stamp, std::function<void()> on_reset);

  // What the reset, set_state and pause services do, for the node's other parts (the interactive markers' menu), with
  // the guard held.
  /// Back to the initial state at t = 0.
  void reset();
  /// The state set, or why not (empty: done).
  std::string setState(const State& state);
  /// Paused or resumed, or why not (empty: done).
  std::string setPaused(bool paused);

private:
  bool onGetEnergy(GetEnergy::Request& req, GetEnergy::Response& res);
  bool onGetEquations(GetEquations::Request& req, GetEquations::Response& res);
  bool onReset(std_srvs::Empty::Request& req, std_srvs::Empty::Response& res);
  bool onSetState(SetState::Request& req, SetState::Response& res);
  bool onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onFindEquilibrium(FindEquilibrium::Request& req, FindEquilibrium::Response& res);
  bool onLinearize(Linearize::Request& req, Linearize::Response& res);
  const char* name() const { return sim_.model().description().name.c_str(); }

  Simulation& sim_;
  StateGuard& guard_;
  RunControl& run_;
  const NodeSettings& settings_;
  std::function<ros::Time()> stamp_;
  std::function<void()> on_reset_;
  std::vector<ros::ServiceServer> servers_;
};

}  // namespace lagrangian_sim
