#include "lagrangian_sim/ros/simulator_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "lagrangian_sim/kinematics.h"

namespace lagrangian_sim
{
namespace
{
std::vector<double> toStd(const Eigen::VectorXd& v)
{
  return std::vector<double>(v.data(), v.data() + v.size());
}

// A duration in seconds as the steady clock's, saturated: 1 / rate or a log period far beyond the clock's range
// (about 292 years in nanoseconds) must not wrap around into the past.
std::chrono::steady_clock::duration clockDuration(double seconds)
{
  using D = std::chrono::steady_clock::duration;
  const double limit = std::chrono::duration<double>(D::max()).count() / 2.0;
  return std::chrono::duration_cast<D>(std::chrono::duration<double>(std::min(std::max(seconds, 0.0), limit)));
}
}  // namespace

SimulatorNode::SimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& /*private_nh*/,
                             std::shared_ptr<const Model> model, const NodeSettings& settings)
    : nh_(nh), model_(model), settings_(settings), sim_(model, settings.integrator, settings.initial)
{
  dt_ = 1.0 / settings_.publish_rate;
  pending_applied_ = Eigen::VectorXd::Zero(model_->inputCount());
  pending_generalized_ = Eigen::VectorXd::Zero(model_->dof());

  joint_states_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  energy_pub_ = nh_.advertise<Energy>("energy", 10);
  if (settings_.publish_clock)
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);

  // Queue size 1: under the zero-order hold only the latest input before a boundary matters, and a flood of
  // messages cannot grow memory. No Nagle delay on inputs.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  if (model_->inputCount() == 1)
    force_sub_ = nh_.subscribe("force", 1, &SimulatorNode::onForceScalar, this, hints);
  else if (model_->inputCount() == 2)
    force_sub_ = nh_.subscribe("force", 1, &SimulatorNode::onForceVector, this, hints);
  else
    throw std::logic_error(model_->description().name +
                           ": the force topic supports 1 (scalar) or 2 (planar vector) "
                           "inputs");
  generalized_force_sub_ = nh_.subscribe("generalized_force", 1, &SimulatorNode::onGeneralizedForce, this, hints);

  services_.push_back(nh_.advertiseService("get_energy", &SimulatorNode::onGetEnergy, this));
  services_.push_back(nh_.advertiseService("get_equations", &SimulatorNode::onGetEquations, this));
  services_.push_back(nh_.advertiseService("reset", &SimulatorNode::onReset, this));
  services_.push_back(nh_.advertiseService("set_state", &SimulatorNode::onSetState, this));
  services_.push_back(nh_.advertiseService("pause", &SimulatorNode::onPause, this));

  const SystemDescription& description = model_->description();
  const auto& frames = description.frames;
  parent_frames_ =
      frameParents(description.name, frames, model_->dof(), static_cast<int>(description.particles.size()));
  for (const FrameInfo& f : frames)
  {
    frame_names_.push_back(frameName(f.name));
    parent_names_.push_back(f.parent ? frameName(f.parent) : settings_.frame_id);
  }
  if (settings_.publish_tf)
    broadcastStaticFrames();

  if (settings_.marker_rate > 0.0)
  {
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", 2);
    visuals_ = model_->visuals(settings_.visual_density);
    for (const VisualInfo& v : visuals_)
    {
      visual_frame_.push_back(frameIndex(frames, v.frame));
      visual_to_frame_.push_back(frameIndex(frames, v.to_frame));
    }
    trails_.resize(visuals_.size());
    // The status text goes just above the system as it starts, sized with it: L is the farthest frame from the root.
    double top = 0.0, extent = 0.2;
    for (const Eigen::Isometry3d& t : rootFrames())
    {
      top = std::max(top, t.translation().z());
      extent = std::max(extent, t.translation().norm());
    }
    text_height_ = std::max(0.05, 0.06 * extent);
    text_z_ = top + 0.1 * extent + text_height_;
  }

  ROS_INFO("%s: %s at %.1f Hz, real-time factor %g%s, topics in '%s'", model_->description().name.c_str(),
           toString(settings_.integrator.type), settings_.publish_rate, settings_.real_time_factor,
           settings_.publish_clock ? ", publishing /clock" : "", nh_.getNamespace().c_str());
}

std::string SimulatorNode::frameName(const char* name) const
{
  return settings_.tf_prefix.empty() ? std::string(name) : settings_.tf_prefix + "/" + name;
}

ros::Time SimulatorNode::stamp() const
{
  return settings_.publish_clock ? ros::Time(sim_.time()) : ros::Time::now();
}

geometry_msgs::TransformStamped SimulatorNode::frameTransform(size_t frame, const Eigen::VectorXd& q,
                                                              const ros::Time& stamp) const
{
  // The frame in its parent, joint by joint, as robot_state_publisher computes it from the URDF.
  const Eigen::Isometry3d local = jointTransform(model_->description().frames[frame], q);
  const Eigen::Quaterniond rotation(local.linear());
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent_names_[frame];
  t.child_frame_id = frame_names_[frame];
  t.transform.translation.x = local.translation().x();
  t.transform.translation.y = local.translation().y();
  t.transform.translation.z = local.translation().z();
  t.transform.rotation.x = rotation.x();
  t.transform.rotation.y = rotation.y();
  t.transform.rotation.z = rotation.z();
  t.transform.rotation.w = rotation.w();
  return t;
}

void SimulatorNode::broadcastStaticFrames()
{
  std::vector<geometry_msgs::TransformStamped> fixed;
  const auto& frames = model_->description().frames;
  for (size_t i = 0; i < frames.size(); ++i)
    if (frames[i].joint == FrameInfo::kFixed)
      fixed.push_back(frameTransform(i, sim_.state().position, stamp()));
  if (!fixed.empty())
    tf_static_.sendTransform(fixed);
}

std::unique_lock<std::mutex> SimulatorNode::lockForCallback()
{
  ++waiting_;
  std::unique_lock<std::mutex> lock(mutex_);
  --waiting_;
  return lock;
}

std::unique_lock<std::mutex> SimulatorNode::lockForLoop()
{
  while (waiting_.load() > 0)
    std::this_thread::yield();
  return std::unique_lock<std::mutex>(mutex_);
}

void SimulatorNode::run()
{
  using Clock = std::chrono::steady_clock;
  ros::AsyncSpinner spinner(1);  // every subscription and service of this node (the global queue)
  spinner.start();
  const bool real_time = settings_.real_time_factor > 0.0;
  const double period_s = real_time ? dt_ / settings_.real_time_factor : 0.0;
  const auto period = std::chrono::duration<double>(period_s);
  const auto idle = clockDuration(dt_);  // while paused at real_time_factor 0: publish at the nominal rate
  Clock::time_point start = Clock::now();
  next_log_ = start;
  long k = 0;
  while (ros::ok())
  {
    // Sleep in slices, so that a long period (a slow rate or real-time factor) still notices shutdown.
    const auto sleepUntil = [](Clock::time_point t)
    {
      for (Clock::time_point now = Clock::now(); now < t && ros::ok(); now = Clock::now())
        std::this_thread::sleep_until(std::min(t, now + std::chrono::milliseconds(100)));
    };
    if (real_time)
    {
      // Absolute deadlines (start + k T): sleeping errors never accumulate into drift.
      const Clock::time_point deadline = start + std::chrono::duration_cast<Clock::duration>(period * k);
      const Clock::time_point now = Clock::now();
      if (now - deadline > period * 20)
      {
        ROS_WARN_THROTTLE(5.0, "%s: %.3g s behind the real-time schedule (%.3g s per output step); skipping ahead",
                          model_->description().name.c_str(), std::chrono::duration<double>(now - deadline).count(),
                          period_s);
        start = now - std::chrono::duration_cast<Clock::duration>(period * k);
      }
      sleepUntil(deadline);
    }
    else
    {
      bool idling;
      {
        auto lock = lockForLoop();
        idling = paused_ || failed_;
      }
      if (idling)
        sleepUntil(Clock::now() + idle);
    }
    if (!ros::ok())
      break;
    {
      auto lock = lockForLoop();
      boundary();
    }
    ++k;
  }
  spinner.stop();
}

void SimulatorNode::fail(const char* where, const std::string& why)
{
  if (failed_)
    return;
  failed_ = true;
  failure_ = why;
  ROS_ERROR(
      "%s: %s failed at t = %.6f s: %s. Paused, still publishing the last good state; call 'reset' or "
      "'set_state' to recover.",
      model_->description().name.c_str(), where, sim_.time(), why.c_str());
}

void SimulatorNode::boundary()
{
  // Nothing that fails here may end the node: whatever throws is handled as an integration failure is (paused, the
  // last good state kept and published, reset or set_state recover).
  try
  {
    applyInputs();
    publishSample();
    recordTrails();
    publishMarkers();
  }
  catch (const std::exception& e)
  {
    fail("publishing", e.what());
  }
  integrateStep();
  try
  {
    logStatus();
  }
  catch (const std::exception& e)
  {
    fail("logging", e.what());
  }
}

std::vector<Eigen::Isometry3d> SimulatorNode::rootFrames() const
{
  return rootTransforms(model_->description().frames, parent_frames_, sim_.state().position);
}

void SimulatorNode::recordTrails()
{
  if (visuals_.empty() || settings_.trail_length <= 0.0)
    return;
  const std::vector<Eigen::Isometry3d> frames = rootFrames();
  const double t = sim_.time();
  for (size_t v = 0; v < visuals_.size(); ++v)
  {
    if (!visuals_[v].trail || visual_frame_[v] < 0)
      continue;
    auto& trail = trails_[v];
    if (!trail.empty() && trail.back().first == t)
      continue;  // paused: the same point
    trail.emplace_back(t, frames[static_cast<size_t>(visual_frame_[v])].translation());
    while (!trail.empty() && trail.front().first < t - settings_.trail_length)
      trail.pop_front();
  }
}

void SimulatorNode::publishMarkers()
{
  if (visuals_.empty())
    return;
  const auto wall = std::chrono::steady_clock::now();
  if (wall < next_markers_)
    return;
  // An absolute schedule: markers go out at step boundaries, so "now + period" would round every period up to a
  // whole number of steps (25 Hz instead of 30 at 100 Hz steps); next += period keeps the average rate.
  const auto period = clockDuration(1.0 / settings_.marker_rate);
  next_markers_ = wall - next_markers_ > period ? wall + period : next_markers_ + period;
  if (markers_pub_.getNumSubscribers() == 0)
    return;

  const ros::Time now = stamp();
  const std::vector<Eigen::Isometry3d> frames = rootFrames();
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
  const auto name = [&](int frame)
  { return frame < 0 ? settings_.frame_id : frame_names_[static_cast<size_t>(frame)]; };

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
        const int parent = visual_frame_[v] >= 0 ? parent_frames_[static_cast<size_t>(visual_frame_[v])] : -1;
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

    if (vis.trail && settings_.trail_length > 0.0 && trails_[v].size() >= 2)
    {
      visualization_msgs::Marker trail;
      trail.header.stamp = now;
      trail.header.frame_id = settings_.frame_id;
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
  if (settings_.show_text)
  {
    visualization_msgs::Marker text;
    text.header.stamp = now;
    text.header.frame_id = settings_.frame_id;
    text.ns = "status";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.action = visualization_msgs::Marker::ADD;
    text.pose.orientation.w = 1.0;
    text.pose.position.z = text_z_;
    text.scale.z = text_height_;
    text.color.r = text.color.g = text.color.b = text.color.a = 1.0f;
    const State s = sim_.state();
    std::ostringstream line;
    line.precision(4);
    line << std::fixed << "t = " << sim_.time()
         << " s   E = " << model_->kineticEnergy(s) + model_->potentialEnergy(s.position) << " J";
    text.text = line.str();
    array.markers.push_back(text);
  }
  markers_pub_.publish(array);
}

void SimulatorNode::applyInputs()
{
  if (settings_.input_timeout > 0.0)
  {
    const double now = sim_.time();
    if (!applied_timed_out_ && pending_applied_.any() && now - applied_since_ > settings_.input_timeout)
    {
      ROS_WARN("%s: no message on '%s' for %.3f s (input_timeout): the force falls back to zero",
               model_->description().name.c_str(), force_sub_.getTopic().c_str(), now - applied_since_);
      pending_applied_.setZero();
      applied_timed_out_ = true;
    }
    if (!generalized_timed_out_ && pending_generalized_.any() && now - generalized_since_ > settings_.input_timeout)
    {
      ROS_WARN("%s: no message on '%s' for %.3f s (input_timeout): the generalised force falls back to zero",
               model_->description().name.c_str(), generalized_force_sub_.getTopic().c_str(), now - generalized_since_);
      pending_generalized_.setZero();
      generalized_timed_out_ = true;
    }
  }
  try
  {
    sim_.setInput(Input{pending_applied_, pending_generalized_});  // free when unchanged
  }
  catch (const std::invalid_argument& e)
  {
    ROS_WARN_THROTTLE(1.0, "%s: rejected the inputs received on '%s' / '%s': %s; the previous ones stay in effect",
                      model_->description().name.c_str(), force_sub_.getTopic().c_str(),
                      generalized_force_sub_.getTopic().c_str(), e.what());
    pending_applied_ = sim_.input().applied;
    pending_generalized_ = sim_.input().generalized;
  }
}

void SimulatorNode::publishSample()
{
  const ros::Time now = stamp();
  if (settings_.publish_clock)
  {
    rosgraph_msgs::Clock c;
    c.clock = now;
    clock_pub_.publish(c);
  }
  // Under simulated time (publish_clock) a paused or failed node's time stands still. A sample stamped like the last
  // one would be a second state at the same instant, which every tf2 listener drops with a TF_REPEATED_DATA warning
  // per frame (some 200 a second at 100 Hz): publish nothing until time moves. /clock goes on, the markers too (rviz
  // keeps showing the system), and the services answer with the current state. Wall-clock stamps always move, so a
  // paused node without publish_clock goes on publishing.
  if (published_ && now == last_stamp_)
    return;
  last_stamp_ = now;
  published_ = true;
  const State s = sim_.state();
  const Dynamics d = sim_.dynamics();

  sensor_msgs::JointState js;
  js.header.stamp = now;
  for (const auto& c : model_->description().coordinates)
    js.name.emplace_back(c.name);
  js.position = toStd(s.position);
  js.velocity = toStd(s.velocity);
  js.effort = toStd(d.generalized_force);
  joint_states_pub_.publish(js);
  energy_pub_.publish(energyMessage(d, now));

  // The notes' plane (e_x, e_y up) is the world x-z plane (REP-103, z up). With use_robot_state_publisher the
  // launch files turn this off and robot_state_publisher computes the same frames from the URDF.
  if (!settings_.publish_tf)
    return;
  const auto& frames = model_->description().frames;
  std::vector<geometry_msgs::TransformStamped> moving;
  for (size_t i = 0; i < frames.size(); ++i)
    if (frames[i].joint != FrameInfo::kFixed)
      moving.push_back(frameTransform(i, s.position, now));
  tf_.sendTransform(moving);
}

void SimulatorNode::integrateStep()
{
  if (paused_ || failed_)
    return;
  try
  {
    sim_.advanceTo(static_cast<double>(step_ + 1) * dt_);
    ++step_;
  }
  catch (const std::exception& e)
  {
    fail("integration", e.what());
  }
}

void SimulatorNode::logStatus()
{
  if (settings_.log_period <= 0.0)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_log_)
    return;
  next_log_ = now + clockDuration(settings_.log_period);
  const State s = sim_.state();
  std::ostringstream line;
  line.precision(4);
  line << std::fixed << "t = " << sim_.time() << " s";
  const auto& coords = model_->description().coordinates;
  for (size_t j = 0; j < coords.size(); ++j)
    line << "  " << coords[j].name << " = " << s.position[static_cast<Eigen::Index>(j)] << " " << coords[j].unit;
  line << "  E = " << model_->kineticEnergy(s) + model_->potentialEnergy(s.position) << " J";
  if (failed_)
    line << "  [integration failed]";
  else if (paused_)
    line << "  [paused]";
  ROS_INFO("%s: %s", model_->description().name.c_str(), line.str().c_str());
}

Energy SimulatorNode::energyMessage(const Dynamics& d, const ros::Time& stamp) const
{
  Energy e;
  e.header.stamp = stamp;
  e.header.frame_id = settings_.frame_id;
  e.kinetic = d.kinetic_energy;
  e.potential = d.potential_energy;
  e.total = d.kinetic_energy + d.potential_energy;
  e.lagrangian = d.lagrangian;
  e.input_work = sim_.inputWork();
  e.action = sim_.action();
  return e;
}

// ---- inputs -----------------------------------------------------------------------------------------------------
void SimulatorNode::setPendingApplied(const Eigen::VectorXd& u)
{
  auto lock = lockForCallback();
  if (!u.allFinite())
  {
    ROS_WARN_THROTTLE(1.0, "%s: rejected a non-finite force on '%s'; the previous force stays in effect",
                      model_->description().name.c_str(), force_sub_.getTopic().c_str());
    return;
  }
  pending_applied_ = u;
  applied_since_ = sim_.time();
  applied_timed_out_ = false;
}

void SimulatorNode::onForceScalar(const std_msgs::Float64ConstPtr& msg)
{
  setPendingApplied(Eigen::VectorXd::Constant(1, msg->data));
}

void SimulatorNode::onForceVector(const geometry_msgs::Vector3ConstPtr& msg)
{
  // World x and z are the notes' e_x and e_y; y is out of the plane and has no effect, but a non-finite one is a
  // bad message like any other.
  setPendingApplied(std::isfinite(msg->y) ? Eigen::Vector2d(msg->x, msg->z) : Eigen::Vector2d::Constant(NAN));
}

void SimulatorNode::onGeneralizedForce(const std_msgs::Float64MultiArrayConstPtr& msg)
{
  const int n = model_->dof();
  const bool finite = std::all_of(msg->data.begin(), msg->data.end(), [](double v) { return std::isfinite(v); });
  if (msg->data.size() != static_cast<size_t>(n) || !finite)
  {
    ROS_WARN_THROTTLE(1.0,
                      "%s: rejected a message on '%s': expected %d finite values (one per coordinate), got %zu%s; "
                      "the previous generalised force stays in effect",
                      model_->description().name.c_str(), generalized_force_sub_.getTopic().c_str(), model_->dof(),
                      msg->data.size(), finite ? "" : " with a non-finite one");
    return;
  }
  auto lock = lockForCallback();
  pending_generalized_ = Eigen::Map<const Eigen::VectorXd>(msg->data.data(), n);
  generalized_since_ = sim_.time();
  generalized_timed_out_ = false;
}

// ---- services ---------------------------------------------------------------------------------------------------
bool SimulatorNode::onGetEnergy(GetEnergy::Request& /*req*/, GetEnergy::Response& res)
{
  auto lock = lockForCallback();
  res.energy = energyMessage(sim_.dynamics(), stamp());
  return true;
}

bool SimulatorNode::onGetEquations(GetEquations::Request& /*req*/, GetEquations::Response& res)
{
  const SystemDescription& d = model_->description();
  Dynamics dyn;
  {
    auto lock = lockForCallback();
    dyn = sim_.dynamics();
  }
  res.system = d.name;
  for (const auto& c : d.coordinates)
    res.coordinates.emplace_back(c.name);
  res.degrees_of_freedom = d.degreesOfFreedom();
  res.particles = static_cast<int>(d.particles.size());
  res.holonomic_constraints = d.eliminated_constraints;
  res.nonholonomic_constraints = 0;
  for (Eigen::Index i = 0; i < dyn.mass_matrix.rows(); ++i)
    for (Eigen::Index j = 0; j < dyn.mass_matrix.cols(); ++j)
      res.mass_matrix.push_back(dyn.mass_matrix(i, j));
  res.bias = toStd(dyn.bias);
  res.generalized_force = toStd(dyn.generalized_force);
  res.acceleration = toStd(dyn.acceleration);
  const EquationText& eq = settings_.equations;
  res.lagrangian = eq.lagrangian;
  res.lagrangian_latex = eq.lagrangian_latex;
  res.kinetic_energy = eq.kinetic_energy;
  res.potential_energy = eq.potential_energy;
  res.generalized_forces = eq.generalized_forces;
  res.equations = eq.equations;
  res.equations_latex = eq.equations_latex;
  return true;
}

bool SimulatorNode::onReset(std_srvs::Empty::Request& /*req*/, std_srvs::Empty::Response& /*res*/)
{
  auto lock = lockForCallback();
  sim_.reset(settings_.initial);
  step_ = 0;
  pending_applied_.setZero();
  pending_generalized_.setZero();
  applied_since_ = generalized_since_ = 0.0;
  applied_timed_out_ = generalized_timed_out_ = false;
  for (auto& trail : trails_)
    trail.clear();
  if (failed_)
    ROS_INFO("%s: recovered from the integration failure by reset", model_->description().name.c_str());
  failed_ = false;
  ROS_INFO("%s: reset to the initial state, t = 0", model_->description().name.c_str());
  return true;
}

bool SimulatorNode::onSetState(SetState::Request& req, SetState::Response& res)
{
  const auto toEigen = [](const std::vector<double>& v)
  { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); };
  const State state{toEigen(req.position), toEigen(req.velocity)};  // copied before the lock is taken
  auto lock = lockForCallback();
  try
  {
    sim_.setState(state);
  }
  catch (const std::invalid_argument& e)
  {
    res.success = false;
    res.message = e.what();
    return true;
  }
  if (failed_)
    ROS_INFO("%s: recovered from the integration failure by set_state", model_->description().name.c_str());
  failed_ = false;
  res.success = true;
  std::ostringstream msg;
  msg << "state set at t = " << sim_.time() << " s";
  res.message = msg.str();
  return true;
}

bool SimulatorNode::onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  auto lock = lockForCallback();
  std::ostringstream msg;
  if (!req.data && failed_)
  {
    res.success = false;
    res.message = "cannot resume: the integration failed (" + failure_ + "); call 'reset' or 'set_state'";
    return true;
  }
  paused_ = req.data;
  msg << (paused_ ? "paused" : "resumed") << " at t = " << sim_.time() << " s";
  res.success = true;
  res.message = msg.str();
  ROS_INFO("%s: %s", model_->description().name.c_str(), res.message.c_str());
  return true;
}

int runSimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, std::shared_ptr<const Model> model,
                     const NodeSettings& settings)
{
  try
  {
    SimulatorNode node(nh, private_nh, std::move(model), settings);
    node.run();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lagrangian_sim
