#include "lagrangian_sim/ros/marker_publisher.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lagrangian_sim/presentation/kinematics.h"

namespace lagrangian_sim
{
MarkerPublisher::MarkerPublisher(ros::NodeHandle& nh, const Model& model, const Presentation& presentation,
                                 const FramePublisher& frames, const NodeSettings& settings)
    : model_(model),
      frames_(frames),
      marker_rate_(settings.marker_rate),
      trail_length_(settings.trail_length),
      show_text_(settings.show_text)
{
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 10);
  visuals_ = presentation.shapes(settings.visual_density);
  for (const VisualInfo& v : visuals_)
  {
    visual_frame_.push_back(frameIndex(frames_.frames(), v.frame));
    visual_to_frame_.push_back(frameIndex(frames_.frames(), v.to_frame));
  }
  trails_.resize(visuals_.size());
  // The status text goes just above the system as it starts, sized with it: L is the farthest frame from the root.
  double top = 0.0, extent = 0.2;
  for (const Eigen::Isometry3d& t : frames_.inRoot(settings.initial.position, 0.0))
  {
    top = std::max(top, t.translation().z());
    extent = std::max(extent, t.translation().norm());
  }
  text_height_ = std::max(0.05, 0.06 * extent);
  text_z_ = top + 0.1 * extent + text_height_;
}

void MarkerPublisher::clearTrails()
{
  for (auto& trail : trails_)
    trail.clear();
}

void MarkerPublisher::record(double t, const Eigen::VectorXd& q)
{
  if (visuals_.empty() || trail_length_ <= 0.0)
    return;
  const std::vector<Eigen::Isometry3d> frames = frames_.inRoot(q, t);
  for (size_t v = 0; v < visuals_.size(); ++v)
  {
    if (!visuals_[v].trail || visual_frame_[v] < 0)
      continue;
    auto& trail = trails_[v];
    if (!trail.empty() && trail.back().first == t)
      continue;  // paused: the same point
    trail.emplace_back(t, frames[static_cast<size_t>(visual_frame_[v])].translation());
    while (!trail.empty() && trail.front().first < t - trail_length_)
      trail.pop_front();
  }
}

void MarkerPublisher::flash(const std::vector<Flash>& flashes)
{
  if (flashes.empty())
    return;
  visualization_msgs::MarkerArray array;
  for (const Flash& f : flashes)
  {
    visualization_msgs::Marker m;
    m.header.stamp = f.stamp;
    m.header.frame_id = frames_.name(-1);
    m.ns = "constraint_events";
    m.id = flashes_++;
    m.type = visualization_msgs::Marker::SPHERE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position.x = f.at.x();
    m.pose.position.y = f.at.y();
    m.pose.position.z = f.at.z();
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 2.0 * text_height_;
    // An impact red, the contact that ends a sequence of them orange, a release green.
    m.color.r = f.kind == "release" ? 0.2f : 1.0f;
    m.color.g = f.kind == "release" ? 0.9f : f.kind == "contact" ? 0.6f : 0.1f;
    m.color.b = 0.1f;
    m.color.a = 0.8f;
    m.lifetime = ros::Duration(0.5);
    array.markers.push_back(m);
  }
  markers_pub_.publish(array);
}

void MarkerPublisher::publishIfDue(const ros::Time& now, double t, const State& state)
{
  if (visuals_.empty())
    return;
  const auto wall = std::chrono::steady_clock::now();
  if (wall < next_markers_)
    return;
  // An absolute schedule: markers go out at step boundaries, so "now + period" would round every period up to a
  // whole number of steps (25 Hz instead of 30 at 100 Hz steps); next += period keeps the average rate.
  const auto period = clockDuration(1.0 / marker_rate_);
  next_markers_ = wall - next_markers_ > period ? wall + period : next_markers_ + period;
  if (markers_pub_.getNumSubscribers() == 0)
    return;

  const std::vector<Eigen::Isometry3d> frames = frames_.inRoot(state.position, t);
  const auto point = [](const Eigen::Vector3d& a)
  {
    geometry_msgs::Point p;
    p.x = a.x();
    p.y = a.y();
    p.z = a.z();
    return p;
  };
  const auto pose = [&](int frame)
  { return frame < 0 ? Eigen::Isometry3d::Identity() : frames[static_cast<size_t>(frame)]; };
  const auto name = [&](int frame) { return frames_.name(frame); };

  visualization_msgs::MarkerArray array;
  for (size_t v = 0; v < visuals_.size(); ++v)
  {
    const VisualInfo& vis = visuals_[v];
    visualization_msgs::Marker m;
    m.header.stamp = now;
    m.header.frame_id = name(visual_frame_[v]);
    m.ns = vis.name;
    m.id = 0;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.frame_locked = true;  // moves with tf between updates
    m.color.r = vis.color[0];
    m.color.g = vis.color[1];
    m.color.b = vis.color[2];
    m.color.a = vis.color[3];
    m.scale.x = vis.size[0];
    m.scale.y = vis.size[1] > 0.0 ? vis.size[1] : vis.size[0];
    m.scale.z = vis.size[2] > 0.0 ? vis.size[2] : vis.size[0];
    // to_frame's origin in this marker's frame. Every frame keeps its y axis along world +-y (frameParents checks
    // it), so the marker's x-z plane is the system's plane.
    const Eigen::Isometry3d in_root = pose(visual_frame_[v]);
    const Eigen::Vector3d rel = in_root.inverse() * pose(visual_to_frame_[v]).translation();
    switch (vis.kind)
    {
      case VisualInfo::kBox:
        m.type = visualization_msgs::Marker::CUBE;
        break;
      case VisualInfo::kSphere:
        m.type = visualization_msgs::Marker::SPHERE;
        break;
      case VisualInfo::kAxialCylinder:
        m.type = visualization_msgs::Marker::CYLINDER;
        m.scale.y = m.scale.x;
        m.scale.z = vis.size[2];
        break;
      case VisualInfo::kCylinder:
        m.type = visualization_msgs::Marker::CYLINDER;
        m.scale.z = vis.size[2];
        m.pose.orientation.x = std::sqrt(0.5);  // the cylinder's axis from z to world y: the axle of a wheel
        m.pose.orientation.w = std::sqrt(0.5);
        break;
      case VisualInfo::kLink:
        m.type = visualization_msgs::Marker::LINE_LIST;
        m.scale.y = m.scale.z = 0.0;
        m.points = {point(Eigen::Vector3d::Zero()), point(rel)};
        break;
      case VisualInfo::kSpring:
      {
        // A zig-zag of size[2] coils with amplitude size[1] across the axis, in the x-z plane: it stretches with r.
        m.type = visualization_msgs::Marker::LINE_STRIP;
        m.scale.y = m.scale.z = 0.0;
        const double length = rel.norm();
        const Eigen::Vector3d across =
            length > 0.0 ? Eigen::Vector3d(-rel.z() / length, 0.0, rel.x() / length) : Eigen::Vector3d::UnitX();
        const int turns = 2 * static_cast<int>(vis.size[2]);
        m.points.push_back(point(Eigen::Vector3d::Zero()));
        for (int i = 0; i < turns; ++i)
        {
          const double f = (i + 0.5) / turns, side = (i % 2 ? -1.0 : 1.0) * vis.size[1];
          m.points.push_back(point(f * rel + side * across));
        }
        m.points.push_back(point(rel));
        break;
      }
      case VisualInfo::kRope:
      {
        // Drawn in the parent frame of both ends (the pulley): up from one end, over the top of the wheel, down.
        m.type = visualization_msgs::Marker::LINE_STRIP;
        m.scale.y = m.scale.z = 0.0;
        const int parent = frames_.parent(visual_frame_[v]);
        m.header.frame_id = name(parent);
        const Eigen::Isometry3d to_parent = pose(parent).inverse();
        const double r = vis.size[1] / 2.0;
        m.points.push_back(point(to_parent * in_root.translation()));
        for (int i = 0; i <= 16; ++i)
        {
          const double a = M_PI * (1.0 - i / 16.0);
          m.points.push_back(point(Eigen::Vector3d(r * std::cos(a), 0.0, r * std::sin(a))));
        }
        m.points.push_back(point(to_parent * pose(visual_to_frame_[v]).translation()));
        break;
      }
    }
    array.markers.push_back(m);

    if (vis.trail && trail_length_ > 0.0 && trails_[v].size() >= 2)
    {
      visualization_msgs::Marker trail;
      trail.header.stamp = now;
      trail.header.frame_id = frames_.name(-1);
      trail.ns = std::string(vis.name) + "_trail";
      trail.type = visualization_msgs::Marker::LINE_STRIP;
      trail.action = visualization_msgs::Marker::ADD;
      trail.pose.orientation.w = 1.0;
      trail.scale.x = 0.005;
      trail.color = m.color;
      trail.color.a = 0.6f;
      for (const auto& tp : trails_[v])
        trail.points.push_back(point(tp.second));
      array.markers.push_back(trail);
    }
  }
  if (show_text_)
  {
    visualization_msgs::Marker text;
    text.header.stamp = now;
    text.header.frame_id = frames_.name(-1);
    text.ns = "status";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.action = visualization_msgs::Marker::ADD;
    text.pose.orientation.w = 1.0;
    text.pose.position.z = text_z_;
    text.scale.z = text_height_;
    text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
    // T + U at t (T may depend on t, for a system file's rheonomic positions); the inputs do not enter either.
    const Dynamics d = model_.dynamics(state, t, model_.zeroInput());
    const double energy = d.kinetic_energy + d.potential_energy;
    std::ostringstream line;
    line.precision(4);
    line << std::fixed << "t = " << t << " s   E = " << energy << " J";
    text.text = line.str();
    array.markers.push_back(text);
  }
  markers_pub_.publish(array);
}

}  // namespace lagrangian_sim
