// The one generic simulator node: any Model, integrated in fixed output steps. It keeps the loop, the samples
// (joint_states, energy, /clock), the status line, the diagnostics and the live reconfiguration; its parts do the
// rest, each taking the simulation by reference: InputHold (the input topics), FramePublisher (tf), MarkerPublisher
// (rviz), PullMarkers (rviz's interactive markers), SimulatorServices (the services), RunControl (running, paused or
// failed), ReconfigureServer (the dynamic_reconfigure protocol). Nothing in it is specific to a system beyond what the
// system's description provides. A new topic or service is a part of its own and one line here. The same class runs in
// a process of its own (runSimulatorNode) and in a nodelet manager (the Simulator nodelet).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/ros/frame_publisher.h"
#include "lagrangian_sim/ros/input_hold.h"
#include "lagrangian_sim/ros/marker_publisher.h"
#include "lagrangian_sim/ros/node_settings.h"
#include "lagrangian_sim/ros/pull_markers.h"
#include "lagrangian_sim/ros/reconfigure_server.h"
#include "lagrangian_sim/ros/run_control.h"
#include "lagrangian_sim/ros/simulator_services.h"
#include "lagrangian_sim/ros/state_guard.h"
#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
/// The system's models built again from parameter values (the private parameters, after a reconfiguration changed
/// some): makeFormulations for a built-in system, the file's compileSystemFormulations for a system file.
using ModelFactory = std::function<Formulations(ParameterSource&)>;

class SimulatorNode
{
public:
  /// nh: the node's namespace (topics, services); private_nh: its private one. Throws std::invalid_argument on bad
  /// settings.
  /// models: the system in both formulations; settings.formulation says which one is integrated. Everything a client
  /// sees (joint_states, tf, markers, set_state) is in minimal coordinates either way. make_models: how the models
  /// are rebuilt when a physical parameter is reconfigured (empty: only the node's settings are reconfigurable).
  SimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const Formulations& models,
                const NodeSettings& settings, ModelFactory make_models = {});
  ~SimulatorNode();

  /// Runs until shutdown or stop(): wait for the next output boundary, apply the inputs received, publish the
  /// sample, integrate one output step. The input topics are drained here, at each boundary (InputHold); the other
  /// subscriptions and the services are served meanwhile by another thread (a spinner of its own with own_spinner,
  /// the nodelet manager's otherwise), so that no request, however large or frequent, holds up the schedule
  /// (deserialising it happens there, without the lock), and no schedule, however far behind, starves them.
  void run(bool own_spinner = true);
  /// Makes run() return at the next boundary (from any thread).
  void stop();

private:
  /// Pauses the node after a failure in the integrate or publish path, keeping the last good state; logged once.
  void fail(const char* where, const std::string& why);
  /// One output boundary, with the guard held by `lock` (released only while waiting in lockstep).
  void boundary(std::unique_lock<std::mutex>& lock);
  /// In lockstep, with the guard held: waits for the input answering the sample just published (received: the
  /// count before it), then applies it. Whether the step should go on (no reset came in meanwhile).
  bool awaitInput(std::unique_lock<std::mutex>& lock, long received);
  void publishSample();
  /// /clock at `now`, at most every kClockPeriod of wall time (with publish_clock).
  void publishClock(const ros::Time& now);
  static constexpr std::chrono::milliseconds kClockPeriod{1};
  void integrateStep();
  void logStatus();
  ros::Time stamp() const;
  bool running() const { return ros::ok() && !stop_; }
  /// The table dynamic_reconfigure clients see: the physical parameters (with make_models), then the settings that
  /// can change at run time.
  std::vector<ReconfigurableParameter> reconfigurableParameters() const;
  /// Takes the changed parameters (through the private parameters and the same readers as at start, so that they are
  /// validated once, in one place) at the next output boundary, or throws std::invalid_argument naming the reason,
  /// with nothing changed.
  void reconfigure(const std::vector<ReconfigurableParameter>& changed);
  /// The node's status on /diagnostics (diagnostic_updater), with the guard taken.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, private_nh_;
  Formulations models_;
  ModelFactory make_models_;
  std::shared_ptr<const Model> model_;
  NodeSettings settings_;
  StateGuard guard_;  // the loop's and the callbacks' access to everything below
  Simulation sim_;
  InputHold inputs_;
  double dt_;      // simulated seconds per output step
  long step_ = 0;  // output steps integrated since the start or the last reset: t = step_ * dt_

  RunControl run_;
  ros::Time last_stamp_;    // of the last sample published
  bool published_ = false;  // a sample has been published (last_stamp_ is meaningful)
  ros::Time last_clock_;    // of the last /clock message
  std::chrono::steady_clock::time_point last_clock_wall_;
  bool clock_published_ = false;

  ros::Publisher joint_states_pub_, energy_pub_, constraint_forces_pub_, constraint_events_pub_, clock_pub_;
  long contact_events_ = 0;  // one-sided constraints' events published, for /diagnostics
  FramePublisher frames_;
  std::unique_ptr<MarkerPublisher> markers_;  // null with marker_rate 0
  std::unique_ptr<PullMarkers> pull_;         // null without interactive_markers
  std::unique_ptr<SimulatorServices> services_;
  std::chrono::steady_clock::time_point next_log_;
  long lockstep_misses_ = 0;       // samples not answered within lockstep_timeout
  long schedule_skips_ = 0;        // times the loop fell more than 20 periods behind the real-time schedule and skipped
  long steps_ = 0;                 // output steps integrated in all (not reset)
  bool schedule_changed_ = false;  // real_time_factor was reconfigured: the loop re-anchors its schedule
  std::atomic<bool> stop_{false};

  // Diagnostics: what the last update saw, for rates over the period since.
  diagnostic_updater::Updater diagnostics_;
  ros::SteadyTimer diagnostics_timer_;
  struct Seen
  {
    std::chrono::steady_clock::time_point wall;
    double sim_time = 0.0;
    long steps = 0, rhs = 0, lockstep_misses = 0, schedule_skips = 0;
  } seen_;
  std::unique_ptr<ReconfigureServer> reconfigure_;
};

/// Constructs the node and runs it; ROS_FATAL and a non-zero result on an error at start.
int runSimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const Formulations& models,
                     const NodeSettings& settings, ModelFactory make_models = {});

}  // namespace lagrangian_sim
