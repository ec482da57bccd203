// The one generic simulator node: any Model, integrated in fixed output steps, with joint states, energy, tf, force
// inputs and services. Nothing in it is specific to a system beyond what the system's definition provides.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/model.h"
#include "lagrangian_sim/ros/node_settings.h"
#include "lagrangian_sim/ros/parameter_reader.h"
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
  /// The simulation and the inputs are shared by the loop and the callbacks. The loop holds them for one boundary
  /// at a time and lets a waiting callback go first, so that a loop running as fast as possible cannot starve them.
  std::unique_lock<std::mutex> lockForCallback();
  std::unique_lock<std::mutex> lockForLoop();
  /// Pauses the node after a failure in the integrate or publish path, keeping the last good state; logged once.
  void fail(const char* where, const std::string& why);
  void boundary();
  void applyInputs();
  void publishSample();
  void integrateStep();
  void logStatus();
  Energy energyMessage(const Dynamics& d, const ros::Time& stamp) const;
  ros::Time stamp() const;
  void broadcastStaticFrames();
  void recordTrails();
  void publishMarkers();
  /// Every frame in the root frame, from the current state.
  std::vector<Eigen::Isometry3d> rootFrames() const;
  /// Frame `frame` in its parent at q.
  geometry_msgs::TransformStamped frameTransform(size_t frame, const Eigen::VectorXd& q, const ros::Time& stamp) const;

  void onForceScalar(const std_msgs::Float64ConstPtr& msg);
  void onForceVector(const geometry_msgs::Vector3ConstPtr& msg);
  void onGeneralizedForce(const std_msgs::Float64MultiArrayConstPtr& msg);
  void setPendingApplied(const Eigen::VectorXd& u);
  bool onGetEnergy(GetEnergy::Request& req, GetEnergy::Response& res);
  bool onGetEquations(GetEquations::Request& req, GetEquations::Response& res);
  bool onReset(std_srvs::Empty::Request& req, std_srvs::Empty::Response& res);
  bool onSetState(SetState::Request& req, SetState::Response& res);
  bool onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);

  std::string frameName(const char* name) const;

  ros::NodeHandle nh_;
  std::shared_ptr<const Model> model_;
  NodeSettings settings_;
  Simulation sim_;
  double dt_;      // simulated seconds per output step
  long step_ = 0;  // output steps integrated since the start or the last reset: t = step_ * dt_

  // Inputs received since the last boundary (zero-order hold: applied at the next one).
  Eigen::VectorXd pending_applied_, pending_generalized_;
  double applied_since_ = 0.0, generalized_since_ = 0.0;  // simulated time each input last arrived
  bool applied_timed_out_ = false, generalized_timed_out_ = false;

  bool paused_ = false;
  bool failed_ = false;  // the integrator failed: paused until reset or set_state
  std::string failure_;
  ros::Time last_stamp_;         // of the last sample published
  bool published_ = false;       // a sample has been published (last_stamp_ is meaningful)
  std::mutex mutex_;             // guards everything above that the callbacks touch (see lockForCallback)
  std::atomic<int> waiting_{0};  // callbacks waiting for mutex_

  ros::Publisher joint_states_pub_, energy_pub_, clock_pub_;
  ros::Subscriber force_sub_, generalized_force_sub_;
  std::vector<ros::ServiceServer> services_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster tf_static_;
  std::vector<std::string> frame_names_, parent_names_;
  std::vector<int> parent_frames_;  // index of each frame's parent frame, -1 for the root (resolved once)

  std::chrono::steady_clock::time_point next_log_, next_markers_;
  ros::Publisher markers_pub_;
  std::vector<VisualInfo> visuals_;
  std::vector<int> visual_frame_, visual_to_frame_;  // frame index of each visual's frame / to_frame (-1: root)
  double text_z_ = 1.0, text_height_ = 0.08;         // m: where the status text sits above the root, and its height
  std::vector<std::deque<std::pair<double, Eigen::Vector3d>>> trails_;  // (simulated t, origin in root) per visual
};

/// Constructs the node and runs it; ROS_FATAL and a non-zero result on an error at start.
int runSimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, std::shared_ptr<const Model> model,
                     const NodeSettings& settings);

}  // namespace lagrangian_sim
