// The system's frames (FrameInfo) on tf, joint by joint as robot_state_publisher computes them from the URDF: fixed
// joints once on tf_static, the moving ones with every sample. It also names the frames (tf_prefix, frame_id), for
// the markers drawn in them.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/ros/node_settings.h"

namespace lagrangian_sim
{
class FramePublisher
{
public:
  /// Resolves every frame's parent once. Throws std::invalid_argument naming a frame if the table is malformed.
  FramePublisher(const Model& model, const NodeSettings& settings);

  /// Goes on with another model of the same system (the same frames, with new parameter values): a reconfiguration.
  void setModel(const Model& model);

  /// The fixed joints, on tf_static.
  void publishStatic(const Eigen::VectorXd& q, const ros::Time& stamp);
  /// The moving joints at q and simulated time t (a system file's positions may depend on it), on tf; nothing is
  /// computed while nobody listens.
  void publish(const Eigen::VectorXd& q, double t, const ros::Time& stamp);

  /// The tf name of frame `frame`, or the root frame's (frame_id) for -1.
  const std::string& name(int frame) const;
  /// The index of frame `frame`'s parent, -1 for the root.
  int parent(int frame) const { return frame < 0 ? -1 : parents_[static_cast<size_t>(frame)]; }
  /// Every frame in the root frame at q and t.
  std::vector<Eigen::Isometry3d> inRoot(const Eigen::VectorXd& q, double t) const;
  const std::vector<FrameInfo>& frames() const { return frames_; }

private:
  geometry_msgs::TransformStamped transform(size_t frame, const Eigen::VectorXd& q, const ros::Time& stamp,
                                            const std::vector<Eigen::Vector3d>* positions = nullptr,
                                            const std::vector<Eigen::Matrix3d>* rotations = nullptr) const;

  const Model* model_;
  std::vector<FrameInfo> frames_;  ///< model_'s, whose offsets hold parameter values
  bool particle_frames_ = false;   ///< some frame sits at its particle's r_i(q, t) (a system file's)
  std::string root_;
  std::vector<int> parents_;
  std::vector<std::string> names_, parent_names_;
  ros::Publisher tf_;  ///< /tf, as tf2_ros::TransformBroadcaster advertises it, with its subscriber count
  tf2_ros::StaticTransformBroadcaster tf_static_;
};

}  // namespace lagrangian_sim
