#include "lagrangian_sim/ros/frame_publisher.h"

#include <boost/make_shared.hpp>
#include <tf2_msgs/TFMessage.h>

#include "lagrangian_sim/presentation/kinematics.h"

namespace lagrangian_sim
{
FramePublisher::FramePublisher(const Model& model, const NodeSettings& settings)
    : model_(&model), frames_(model.description().frames), root_(settings.frame_id)
{
  tf_ = ros::NodeHandle().advertise<tf2_msgs::TFMessage>("/tf", 100);
  particle_frames_ = hasParticleFrames(frames_);
  const SystemDescription& d = model.description();
  parents_ = frameParents(d.name, frames_, model.coordinateCount(), d.points(), framesInPlane(d));
  const auto prefixed = [&](const std::string& name)
  { return settings.tf_prefix.empty() ? name : settings.tf_prefix + "/" + name; };
  for (const FrameInfo& f : frames_)
  {
    names_.push_back(prefixed(f.name));
    parent_names_.push_back(f.parent.empty() ? root_ : prefixed(f.parent));
  }
}

void FramePublisher::setModel(const Model& model)
{
  model_ = &model;
  frames_ = model.description().frames;
}

const std::string& FramePublisher::name(int frame) const
{
  return frame < 0 ? root_ : names_[static_cast<size_t>(frame)];
}

std::vector<Eigen::Isometry3d> FramePublisher::inRoot(const Eigen::VectorXd& q, double t) const
{
  if (!particle_frames_)
    return rootTransforms(frames_, parents_, q);
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix3d> rotations;
  model_->pointsAndRotationsInWorld(q, t, positions, rotations);
  return rootTransforms(frames_, parents_, q, &positions, &rotations);
}

geometry_msgs::TransformStamped FramePublisher::transform(size_t frame, const Eigen::VectorXd& q,
                                                          const ros::Time& stamp,
                                                          const std::vector<Eigen::Vector3d>* positions,
                                                          const std::vector<Eigen::Matrix3d>* rotations) const
{
  // The frame in its parent, joint by joint, as robot_state_publisher computes it from the URDF.
  const Eigen::Isometry3d local = jointTransform(frames_[frame], q, positions, rotations);
  const Eigen::Quaterniond rotation = Eigen::Quaterniond(local.linear()).normalized();
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent_names_[frame];
  t.child_frame_id = names_[frame];
  t.transform.translation.x = local.translation().x();
  t.transform.translation.y = local.translation().y();
  t.transform.translation.z = local.translation().z();
  t.transform.rotation.x = rotation.x();
  t.transform.rotation.y = rotation.y();
  t.transform.rotation.z = rotation.z();
  t.transform.rotation.w = rotation.w();
  return t;
}

void FramePublisher::publishStatic(const Eigen::VectorXd& q, const ros::Time& stamp)
{
  std::vector<geometry_msgs::TransformStamped> fixed;
  for (size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].joint == FrameInfo::kFixed)
      fixed.push_back(transform(i, q, stamp));
  if (!fixed.empty())
    tf_static_.sendTransform(fixed);
}

void FramePublisher::publish(const Eigen::VectorXd& q, double t, const ros::Time& stamp)
{
  if (tf_.getNumSubscribers() == 0)
    return;
  // The notes' plane (e_x, e_y up) is the world x-z plane (REP-103, z up).
  const auto moving = boost::make_shared<tf2_msgs::TFMessage>();
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix3d> rotations;
  if (particle_frames_)
    model_->pointsAndRotationsInWorld(q, t, positions, rotations);
  for (size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].joint != FrameInfo::kFixed)
      moving->transforms.push_back(
          transform(i, q, stamp, particle_frames_ ? &positions : nullptr, particle_frames_ ? &rotations : nullptr));
  tf_.publish(moving);
}

}  // namespace lagrangian_sim
