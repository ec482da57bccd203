// The rviz interactive markers that pull a system by its particles and bodies (~interactive_markers): one at each
// point (Model::pointsInWorld's: the particles, then the bodies' centres of mass, a URDF's links), named after it, on
// the interactive_markers protocol in `pull/` of the node's namespace. Dragging one pulls its point towards the
// marker with the spring-damper of model/point_pull.h (~pull_stiffness, ~pull_damping, ~pull_max_force), evaluated
// at each output boundary and held over the step as the force topics are, so its work is the energy ledger's input
// work; releasing the mouse ends the pull. The force is drawn as an arrow on `pull_force`. Each marker's menu pauses
// and resumes, resets, and holds the system at rest with the point at the marker ("hold here").
//
// rviz's feedback is validated as it arrives (a marker of ours, in frame_id, a finite pose within 1e6 m), on the
// callback thread without the guard, and taken at the next boundary by the loop: a pull starts, moves and ends at
// output boundaries only, so that a run under /clock with the same feedback repeats bit for bit.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <interactive_markers/interactive_marker_server.h>
#include <ros/ros.h>
#include <visualization_msgs/InteractiveMarkerFeedback.h>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/model/point_pull.h"
#include "lagrangian_sim/ros/node_settings.h"

namespace lagrangian_sim
{
class PullMarkers
{
public:
  /// What the menu does, called at a boundary with the guard held: the node's services' own reset, set_state and
  /// pause (SimulatorServices); set_state and pause return why they refused (empty: done).
  struct Actions
  {
    std::function<void()> reset;
    std::function<std::string(const State&)> set_state;
    std::function<std::string(bool)> set_paused;
  };
  /// The markers of sim's system, in nh's namespace. `sim` and `settings` (read at each boundary: the pull's
  /// parameters can be reconfigured) must outlive it. std::invalid_argument for a system of no points.
  PullMarkers(const ros::NodeHandle& nh, const Simulation& sim, const NodeSettings& settings, Actions actions);
  ~PullMarkers();

  /// At a boundary, with the guard held: takes the feedback received since the last one (a pull started, moved or
  /// ended; a menu entry chosen), and returns the pull's generalised force on the integrated model's coordinates at
  /// the current state (empty without a pull).
  Eigen::VectorXd boundary();
  /// With the guard held: the markers follow their points, and the pull's arrow is drawn, at marker_rate (wall).
  void publishIfDue(const ros::Time& stamp);
  /// A reset: the pull ends.
  void release();

  /// How the markers are named: the particles' and bodies' names, in the points' order.
  const std::vector<std::string>& names() const { return names_; }

private:
  struct Event
  {
    int point;
    uint8_t type;  // visualization_msgs::InteractiveMarkerFeedback's event_type
    uint32_t menu_entry;
    Eigen::Vector3d at;
  };
  enum MenuEntry : uint32_t
  {
    kPause = 1,
    kResume,
    kReset,
    kHoldHere,
  };
  void onFeedback(const visualization_msgs::InteractiveMarkerFeedbackConstPtr& f);
  /// Why a feedback message is refused (empty: it is taken), and its marker's point.
  std::string refusal(const visualization_msgs::InteractiveMarkerFeedback& f, int& point) const;
  void take(const Event& e);
  void holdHere(const Event& e);
  visualization_msgs::InteractiveMarker marker(int point, const Eigen::Vector3d& at) const;

  const Simulation& sim_;
  const NodeSettings& settings_;
  Actions actions_;
  std::vector<std::string> names_;
  std::unique_ptr<interactive_markers::InteractiveMarkerServer> server_;
  ros::Subscriber feedback_;  // beside the server's own, which ignores unknown markers without a word
  ros::Publisher force_pub_;

  std::mutex inbox_mutex_;  // the callback thread's events, for the loop
  std::vector<Event> inbox_;

  int pulled_ = -1;  // the point being pulled, -1: none
  PointPull pull_;
  PullForce force_;  // at the last boundary
  bool arrow_shown_ = false;
  std::vector<Eigen::Vector3d> shown_;  // where each marker was last put
  std::chrono::steady_clock::time_point next_publish_;
};

}  // namespace lagrangian_sim
