// The rviz markers of a system: its visuals() (sized from its parameters) in the tf frames of a FramePublisher,
// the bodies, links, springs and ropes, trails of the last trail_length simulated seconds, and a status text with t
// and E. Published at marker_rate (wall clock), and only while someone listens.
#pragma once

#include <chrono>
#include <deque>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/presentation/presentation.h"
#include "lagrangian_sim/ros/frame_publisher.h"
#include "lagrangian_sim/ros/node_settings.h"

namespace lagrangian_sim
{
class MarkerPublisher
{
public:
  /// Advertises `markers` in nh's namespace: the shapes of `presentation`. `frames` and `model` must outlive it.
  MarkerPublisher(ros::NodeHandle& nh, const Model& model, const Presentation& presentation,
                  const FramePublisher& frames, const NodeSettings& settings);

  /// Whether this boundary needs the state: trails are drawn, or the markers are due.
  bool wantsState() const
  {
    return !visuals_.empty() && (trail_length_ > 0.0 || std::chrono::steady_clock::now() >= next_markers_);
  }
  /// Adds the bodies' positions at q to their trails (every boundary; a repeated t adds nothing).
  void record(double t, const Eigen::VectorXd& q);
  /// Publishes the markers of `state` at simulated time t, stamped `stamp`, if marker_rate says it is time.
  void publishIfDue(const ros::Time& stamp, double t, const State& state);
  void clearTrails();
  /// A constraint event's flash (a one-sided constraint's impact, contact or release, by its kind): a sphere at
  /// `at` (in the root frame) for half a second of wall time.
  struct Flash
  {
    ros::Time stamp;
    Eigen::Vector3d at;
    std::string kind;
  };
  /// The flashes of one output step's events, in one message (a burst of late bounces would overrun the queue).
  void flash(const std::vector<Flash>& flashes);

private:
  const Model& model_;
  const FramePublisher& frames_;
  double marker_rate_, trail_length_;
  bool show_text_;
  ros::Publisher markers_pub_;
  std::vector<VisualInfo> visuals_;
  std::vector<int> visual_frame_, visual_to_frame_;  // frame index of each visual's frame / to_frame (-1: root)
  double text_z_ = 1.0, text_height_ = 0.08;         // m: where the status text sits above the root, and its height
  std::vector<std::deque<std::pair<double, Eigen::Vector3d>>> trails_;  // (simulated t, origin in root) per visual
  std::chrono::steady_clock::time_point next_markers_;
  int flashes_ = 0;  // the flashes' marker ids, each its own
};

}  // namespace lagrangian_sim
