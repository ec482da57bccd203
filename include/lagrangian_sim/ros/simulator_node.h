// The one generic simulator node: any Model, integrated in fixed output steps. It keeps the loop, the samples
// (joint_states, energy, /clock), the services and the status line; its parts do the rest: InputHold (the input
// topics), FramePublisher (tf), MarkerPublisher (rviz). Nothing in it is specific to a system beyond what the
// system's definition provides.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>

#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/model.h"
#include "lagrangian_sim/ros/frame_publisher.h"
#include "lagrangian_sim/ros/input_hold.h"
#include "lagrangian_sim/ros/marker_publisher.h"
#include "lagrangian_sim/ros/node_settings.h"
#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/state_guard.h"
#include "lagrangian_sim/simulation.h"

namespace lagrangian_sim
{
class SimulatorNode
{
public:
  /// nh: the node's namespace (topics, services); private_nh: its private one. Throws std::invalid_argument on bad
  /// settings.
  SimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, std::shared_ptr<const Model> model,
                const NodeSettings& settings);

  /// Runs until shutdown: wait for the next output boundary, apply the inputs received, publish the sample, integrate
  /// one output step. Subscriptions and services are served meanwhile by a spinner thread of their own, so that no
  /// message or request, however large or frequent, holds up the schedule (deserialising it happens there, without
  /// the lock), and no schedule, however far behind, starves them.
  void run();

private:
  /// Pauses the node after a failure in the integrate or publish path, keeping the last good state; logged once.
  void fail(const char* where, const std::string& why);
  void boundary();
  void publishSample();
  void integrateStep();
  void logStatus();
  Energy energyMessage(const Dynamics& d, const ros::Time& stamp) const;
  ros::Time stamp() const;

  bool onGetEnergy(GetEnergy::Request& req, GetEnergy::Response& res);
  bool onGetEquations(GetEquations::Request& req, GetEquations::Response& res);
  bool onReset(std_srvs::Empty::Request& req, std_srvs::Empty::Response& res);
  bool onSetState(SetState::Request& req, SetState::Response& res);
  bool onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);

  ros::NodeHandle nh_;
  std::shared_ptr<const Model> model_;
  NodeSettings settings_;
  StateGuard guard_;  // the loop's and the callbacks' access to everything below
  Simulation sim_;
  InputHold inputs_;
  double dt_;      // simulated seconds per output step
  long step_ = 0;  // output steps integrated since the start or the last reset: t = step_ * dt_

  bool paused_ = false;
  bool failed_ = false;  // the integrator failed: paused until reset or set_state
  std::string failure_;
  ros::Time last_stamp_;    // of the last sample published
  bool published_ = false;  // a sample has been published (last_stamp_ is meaningful)

  ros::Publisher joint_states_pub_, energy_pub_, clock_pub_;
  std::vector<ros::ServiceServer> services_;
  FramePublisher frames_;
  std::unique_ptr<MarkerPublisher> markers_;  // null with marker_rate 0
  std::chrono::steady_clock::time_point next_log_;
};

/// Constructs the node and runs it; ROS_FATAL and a non-zero result on an error at start.
int runSimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, std::shared_ptr<const Model> model,
                     const NodeSettings& settings);

}  // namespace lagrangian_sim
