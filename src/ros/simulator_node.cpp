#include "lagrangian_sim/ros/simulator_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

namespace lagrangian_sim
{
namespace
{
std::vector<double> toStd(const Eigen::VectorXd& v)
{
  return std::vector<double>(v.data(), v.data() + v.size());
}
}  // namespace

SimulatorNode::SimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& /*private_nh*/,
                             std::shared_ptr<const Model> model, const NodeSettings& settings)
    : nh_(nh),
      model_(model),
      settings_(settings),
      sim_(model, settings.integrator, settings.initial),
      inputs_(nh_, sim_, guard_, settings.input_timeout),
      frames_(*model_, settings_)
{
  dt_ = 1.0 / settings_.publish_rate;
  joint_states_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  energy_pub_ = nh_.advertise<Energy>("energy", 10);
  if (settings_.publish_clock)
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);

  services_.push_back(nh_.advertiseService("get_energy", &SimulatorNode::onGetEnergy, this));
  services_.push_back(nh_.advertiseService("get_equations", &SimulatorNode::onGetEquations, this));
  services_.push_back(nh_.advertiseService("reset", &SimulatorNode::onReset, this));
  services_.push_back(nh_.advertiseService("set_state", &SimulatorNode::onSetState, this));
  services_.push_back(nh_.advertiseService("pause", &SimulatorNode::onPause, this));

  if (settings_.publish_tf)
    frames_.publishStatic(sim_.state().position, stamp());
  if (settings_.marker_rate > 0.0)
    markers_ = std::make_unique<MarkerPublisher>(nh_, *model_, frames_, settings_);

  ROS_INFO("%s: %s at %.1f Hz, real-time factor %g%s, topics in '%s'", model_->description().name.c_str(),
           toString(settings_.integrator.type), settings_.publish_rate, settings_.real_time_factor,
           settings_.publish_clock ? ", publishing /clock" : "", nh_.getNamespace().c_str());
}

ros::Time SimulatorNode::stamp() const
{
  return settings_.publish_clock ? ros::Time(sim_.time()) : ros::Time::now();
}

void SimulatorNode::run()
{
  using Clock = std::chrono::steady_clock;
  ros::AsyncSpinner spinner(1);  // every subscription and service of this node (the global queue)
  spinner.start();
  const bool real_time = settings_.real_time_factor > 0.0;
  const double period_s = real_time ? dt_ / settings_.real_time_factor : 0.0;
  const auto period = std::chrono::duration<double>(period_s);
  const auto idle_period = clockDuration(dt_);  // while paused at real_time_factor 0: publish at the nominal rate
  Clock::time_point start = Clock::now();
  next_log_ = start;
  // Sleep in slices, so that a long period (a slow rate or real-time factor) still notices shutdown.
  const auto sleepUntil = [](Clock::time_point t)
  {
    for (Clock::time_point now = Clock::now(); now < t && ros::ok(); now = Clock::now())
      std::this_thread::sleep_until(std::min(t, now + std::chrono::milliseconds(100)));
  };
  long k = 0;
  while (ros::ok())
  {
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
      if (!ros::ok())
        break;
    }
    bool idle;
    {
      auto lock = guard_.forLoop();
      boundary();
      idle = paused_ || failed_;
    }
    ++k;
    if (!real_time && idle)
      sleepUntil(Clock::now() + idle_period);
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
    inputs_.apply();
    publishSample();
    if (markers_)
    {
      const State state = sim_.state();
      markers_->record(sim_.time(), state.position);
      markers_->publishIfDue(stamp(), sim_.time(), state);
    }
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

  // With use_robot_state_publisher the launch files turn this off and robot_state_publisher computes the same frames
  // from the URDF.
  if (settings_.publish_tf)
    frames_.publish(s.position, now);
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

// ---- services ---------------------------------------------------------------------------------------------------
bool SimulatorNode::onGetEnergy(GetEnergy::Request& /*req*/, GetEnergy::Response& res)
{
  auto lock = guard_.forCallback();
  res.energy = energyMessage(sim_.dynamics(), stamp());
  return true;
}

bool SimulatorNode::onGetEquations(GetEquations::Request& /*req*/, GetEquations::Response& res)
{
  const SystemDescription& d = model_->description();
  Dynamics dyn;
  {
    auto lock = guard_.forCallback();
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
  auto lock = guard_.forCallback();
  sim_.reset(settings_.initial);
  step_ = 0;
  inputs_.clear();
  if (markers_)
    markers_->clearTrails();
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
  auto lock = guard_.forCallback();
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
  auto lock = guard_.forCallback();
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
