#include "lagrangian_sim/ros/pull_markers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <visualization_msgs/Marker.h>

namespace lagrangian_sim
{
namespace
{
using visualization_msgs::InteractiveMarkerFeedback;

/// Farther than this from the root frame's origin a target is refused: no drag in rviz reaches it, and k times the
/// distance stays far from overflow.
constexpr double kMaxTargetDistance = 1e6;
/// "Hold here" puts the point within this of the marker, or refuses (m).
constexpr double kHoldTolerance = 1e-6;
/// An event that only says a marker must be put back on its point at the next publication (a refused pose, which the
/// interactive-marker server has already taken for the marker).
constexpr uint8_t kPutBack = std::numeric_limits<uint8_t>::max();

geometry_msgs::Point point(const Eigen::Vector3d& v)
{
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

geometry_msgs::Pose pose(const Eigen::Vector3d& at)
{
  geometry_msgs::Pose p;
  p.position = point(at);
  p.orientation.w = 1.0;
  return p;
}

bool finite(const geometry_msgs::Pose& p)
{
  for (double v :
       {p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w})
    if (!std::isfinite(v))
      return false;
  return true;
}

visualization_msgs::MenuEntry menuEntry(uint32_t id, const char* title)
{
  visualization_msgs::MenuEntry e;
  e.id = id;
  e.parent_id = 0;
  e.title = title;
  e.command_type = visualization_msgs::MenuEntry::FEEDBACK;
  return e;
}
}  // namespace

PullMarkers::PullMarkers(const ros::NodeHandle& nh, const Simulation& sim, const NodeSettings& settings,
                         Actions actions)
    : sim_(sim), settings_(settings), actions_(std::move(actions))
{
  const SystemDescription& d = sim.model().description();
  for (const ParticleInfo& p : d.particles)
    names_.push_back(p.name);
  for (const BodyInfo& b : d.bodies)
    names_.push_back(b.name);
  const std::vector<Eigen::Vector3d> points = sim.model().pointsInWorld(sim.state().position, sim.time());
  if (points.empty() || points.size() != names_.size())
    throw std::invalid_argument(d.name + ": interactive markers need particles or bodies to pull, and it has none");
  if (sim.integratedModel().pointsInWorld(sim.integratedState().position, sim.time()).size() != points.size())
    throw std::invalid_argument(d.name + ": the integrated formulation's points are not the system's");

  ros::NodeHandle node(nh);
  // The absolute name: in a nodelet manager a relative one would resolve in the manager's namespace.
  server_ = std::make_unique<interactive_markers::InteractiveMarkerServer>(node.resolveName("pull"), "", true);
  shown_ = points;
  for (std::size_t i = 0; i < points.size(); ++i)
    server_->insert(marker(static_cast<int>(i), points[i]));
  server_->applyChanges();
  feedback_ = node.subscribe("pull/feedback", 100, &PullMarkers::onFeedback, this);
  force_pub_ = node.advertise<visualization_msgs::Marker>("pull_force", 10);
  ROS_INFO(
      "%s: interactive markers on '%s' (%zu: the particles and bodies), pulling with %g N/m, %g N s/m, at most %g N",
      d.name.c_str(), node.resolveName("pull/update").c_str(), names_.size(), settings_.pull_stiffness,
      settings_.pull_damping, settings_.pull_max_force);
}

PullMarkers::~PullMarkers()
{
  feedback_.shutdown();
  server_.reset();  // clears the markers in rviz
}

visualization_msgs::InteractiveMarker PullMarkers::marker(int point, const Eigen::Vector3d& at) const
{
  visualization_msgs::InteractiveMarker m;
  m.header.frame_id = settings_.frame_id;
  m.name = names_[static_cast<std::size_t>(point)];
  m.description = m.name;
  m.scale = 0.25;
  m.pose = pose(at);

  visualization_msgs::Marker sphere;
  sphere.type = visualization_msgs::Marker::SPHERE;
  sphere.scale.x = sphere.scale.y = sphere.scale.z = 0.09;
  sphere.color.r = 1.0;
  sphere.color.g = 0.75;
  sphere.color.b = 0.1;
  sphere.color.a = 0.6;
  sphere.pose.orientation.w = 1.0;

  visualization_msgs::InteractiveMarkerControl drag;
  drag.name = "pull";
  drag.always_visible = true;
  drag.markers.push_back(sphere);
  if (sim_.model().dimension() == 2)
  {
    // rviz moves a MOVE_PLANE control in the plane normal to its x axis: turned onto world y, the x-z plane, where a
    // planar system lives.
    drag.interaction_mode = visualization_msgs::InteractiveMarkerControl::MOVE_PLANE;
    drag.orientation.w = std::sqrt(0.5);
    drag.orientation.z = std::sqrt(0.5);
  }
  else
  {
    drag.interaction_mode = visualization_msgs::InteractiveMarkerControl::MOVE_3D;
    drag.orientation.w = 1.0;
  }
  m.controls.push_back(drag);
  m.menu_entries = {menuEntry(kPause, "pause"), menuEntry(kResume, "resume"), menuEntry(kReset, "reset"),
                    menuEntry(kHoldHere, "hold here")};
  return m;
}

std::string PullMarkers::refusal(const InteractiveMarkerFeedback& f, int& point) const
{
  const auto name = std::find(names_.begin(), names_.end(), f.marker_name);
  if (name == names_.end())
  {
    std::string known;
    for (const std::string& n : names_)
      known += (known.empty() ? "'" : ", '") + n + "'";
    return "no marker is called '" + f.marker_name + "' (the markers: " + known + ")";
  }
  point = static_cast<int>(name - names_.begin());
  if (!f.header.frame_id.empty() && f.header.frame_id != settings_.frame_id)
    return "its pose is in frame '" + f.header.frame_id + "', not the markers' '" + settings_.frame_id + "'";
  if (!finite(f.pose))
    return "its pose is not finite";
  const double distance = std::hypot(f.pose.position.x, f.pose.position.y, f.pose.position.z);
  if (distance > kMaxTargetDistance)
  {
    std::ostringstream msg;
    msg << "its pose is " << distance << " m from the origin of '" << settings_.frame_id << "' (at most "
        << kMaxTargetDistance << " m)";
    return msg.str();
  }
  if (f.event_type == InteractiveMarkerFeedback::MENU_SELECT &&
      (f.menu_entry_id < kPause || f.menu_entry_id > kHoldHere))
    return "it chose menu entry " + std::to_string(f.menu_entry_id) + ", which the menu does not have";
  return {};
}

void PullMarkers::onFeedback(const visualization_msgs::InteractiveMarkerFeedbackConstPtr& f)
{
  if (f->event_type == InteractiveMarkerFeedback::KEEP_ALIVE ||
      f->event_type == InteractiveMarkerFeedback::BUTTON_CLICK)
    return;
  if (f->event_type > InteractiveMarkerFeedback::MOUSE_UP)
  {
    ROS_WARN_THROTTLE(1.0, "%s: refused feedback from '%s' on '%s': event type %d is not interactive_markers'",
                      sim_.model().description().name.c_str(), f->client_id.c_str(), feedback_.getTopic().c_str(),
                      f->event_type);
    return;
  }
  int point = -1;
  const std::string why = refusal(*f, point);
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (!why.empty())
  {
    ROS_WARN_THROTTLE(1.0, "%s: refused feedback from '%s' on '%s': %s", sim_.model().description().name.c_str(),
                      f->client_id.c_str(), feedback_.getTopic().c_str(), why.c_str());
    if (point >= 0)
      inbox_.push_back(Event{point, kPutBack, 0, Eigen::Vector3d::Zero()});
    return;
  }
  inbox_.push_back(Event{point, f->event_type, f->menu_entry_id,
                         Eigen::Vector3d(f->pose.position.x, f->pose.position.y, f->pose.position.z)});
}

Eigen::VectorXd PullMarkers::boundary()
{
  std::vector<Event> events;
  {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    events.swap(inbox_);
  }
  for (const Event& e : events)
    take(e);
  if (pulled_ < 0)
    return {};
  pull_.point = pulled_;
  pull_.stiffness = settings_.pull_stiffness;
  pull_.damping = settings_.pull_damping;
  pull_.max_force = settings_.pull_max_force;
  force_ = pullForce(sim_.integratedModel(), sim_.integratedState(), sim_.time(), pull_);
  return force_.generalized;
}

void PullMarkers::take(const Event& e)
{
  const char* system = sim_.model().description().name.c_str();
  const std::string& name = names_[static_cast<std::size_t>(e.point)];
  const auto putBack = [&] { shown_[static_cast<std::size_t>(e.point)].setConstant(NAN); };
  switch (e.type)
  {
    case kPutBack:
      putBack();
      break;
    case InteractiveMarkerFeedback::MOUSE_DOWN:
    case InteractiveMarkerFeedback::POSE_UPDATE:
      if (pulled_ != e.point)
      {
        if (pulled_ >= 0)
          shown_[static_cast<std::size_t>(pulled_)].setConstant(NAN);
        ROS_INFO("%s: pulling '%s' at t = %.6g s", system, name.c_str(), sim_.time());
      }
      pulled_ = e.point;
      pull_.target = e.at;
      break;
    case InteractiveMarkerFeedback::MOUSE_UP:
      if (pulled_ == e.point)
      {
        ROS_INFO("%s: released '%s' at t = %.6g s", system, name.c_str(), sim_.time());
        pulled_ = -1;
      }
      putBack();
      break;
    case InteractiveMarkerFeedback::MENU_SELECT:
      if (e.menu_entry == kHoldHere)
        holdHere(e);
      else if (e.menu_entry == kReset)
        actions_.reset();
      else if (const std::string refused = actions_.set_paused(e.menu_entry == kPause); !refused.empty())
        ROS_WARN("%s: '%s' from the menu of '%s' refused: %s", system, e.menu_entry == kPause ? "pause" : "resume",
                 name.c_str(), refused.c_str());
      putBack();
      break;
    default:
      break;
  }
}

void PullMarkers::holdHere(const Event& e)
{
  const Model& model = sim_.model();  // set_state speaks its coordinates
  const char* system = model.description().name.c_str();
  const std::string& name = names_[static_cast<std::size_t>(e.point)];
  const PointReach reach = reachPoint(model, sim_.state().position, sim_.time(), e.point, e.at);
  if (!(reach.miss <= kHoldTolerance))
  {
    ROS_WARN(
        "%s: 'hold here' refused: '%s' cannot be put at the marker (%.4g, %.4g, %.4g): the nearest configuration "
        "found leaves it %.4g m away",
        system, name.c_str(), e.at.x(), e.at.y(), e.at.z(), reach.miss);
    return;
  }
  const std::string refused = actions_.set_state(State{reach.position, Eigen::VectorXd::Zero(model.coordinateCount())});
  if (!refused.empty())
  {
    ROS_WARN("%s: 'hold here' refused: %s", system, refused.c_str());
    return;
  }
  ROS_INFO("%s: '%s' held at the marker (%.4g, %.4g, %.4g), at rest, at t = %.6g s", system, name.c_str(), e.at.x(),
           e.at.y(), e.at.z(), sim_.time());
  if (pulled_ == e.point)
    pulled_ = -1;
}

void PullMarkers::release()
{
  if (pulled_ >= 0)
    shown_[static_cast<std::size_t>(pulled_)].setConstant(NAN);
  pulled_ = -1;
}

void PullMarkers::publishIfDue(const ros::Time& stamp)
{
  const auto now = std::chrono::steady_clock::now();
  if (now < next_publish_)
    return;
  next_publish_ = now + clockDuration(1.0 / (settings_.marker_rate > 0.0 ? settings_.marker_rate : 30.0));
  const std::vector<Eigen::Vector3d> points = sim_.model().pointsInWorld(sim_.state().position, sim_.time());
  std_msgs::Header header;
  header.frame_id = settings_.frame_id;
  header.stamp = stamp;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    // The dragged marker at the pull's target: the server takes a drag's poses itself, but not from a second client
    // within a second of another's (by ros::Time, which under /clock can be that close to 0 after a reset).
    const Eigen::Vector3d at = static_cast<int>(i) == pulled_ ? pull_.target : points[i];
    if ((at - shown_[i]).norm() <= 1e-9)
      continue;
    server_->setPose(names_[i], pose(at), header);
    shown_[i] = at;
  }
  server_->applyChanges();

  if (pulled_ < 0 && !arrow_shown_)
    return;
  visualization_msgs::Marker arrow;
  arrow.header = header;
  arrow.ns = "pull";
  arrow.id = 0;
  arrow.type = visualization_msgs::Marker::ARROW;
  arrow.action = pulled_ >= 0 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  arrow.pose.orientation.w = 1.0;
  if (pulled_ >= 0)
  {
    // From the point along F, as long as the spring's stretch that would give it (to the marker for an uncapped,
    // undamped pull).
    arrow.points = {point(force_.at), point(force_.at + force_.force / settings_.pull_stiffness)};
    arrow.scale.x = 0.015;
    arrow.scale.y = 0.035;
    arrow.scale.z = 0.05;
    arrow.color.r = 1.0;
    arrow.color.g = 0.45;
    arrow.color.a = 1.0;
  }
  force_pub_.publish(arrow);
  arrow_shown_ = pulled_ >= 0;
}

}  // namespace lagrangian_sim
