#include "lagrangian_sim/ros/simulator_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "lagrangian_sim/ConstraintForces.h"
#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/ros/sample_messages.h"

namespace lagrangian_sim
{
SimulatorNode::SimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& /*private_nh*/,
                             const Formulations& models, const NodeSettings& settings)
    : nh_(nh),
      model_(models.minimal),
      settings_(settings),
      sim_(models, settings.formulation, settings.integrator, settings.initial),
      inputs_(nh_, sim_, guard_, settings.input_timeout, models.presentation.inputs_are_planar_force),
      frames_(*model_, settings_)
{
  dt_ = 1.0 / settings_.publish_rate;
  joint_states_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  energy_pub_ = nh_.advertise<Energy>("energy", 10);
  constraint_forces_pub_ = nh_.advertise<ConstraintForces>("constraint_forces", 10);
  if (settings_.publish_clock)
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);

  if (settings_.publish_tf)
    frames_.publishStatic(sim_.state().position, stamp());
  if (settings_.marker_rate > 0.0)
    markers_ = std::make_unique<MarkerPublisher>(nh_, *model_, models.presentation, frames_, settings_);
  // Last: a service may be called as soon as it is advertised, and the spinner thread serves it from run() on.
  services_ = std::make_unique<SimulatorServices>(
      nh_, sim_, guard_, run_, settings_, [this] { return stamp(); },
      [this]
      {
        step_ = 0;
        inputs_.clear();
        if (markers_)
          markers_->clearTrails();
      });

  ROS_INFO("%s: %s formulation, %s at %.1f Hz, real-time factor %g%s%s, topics in '%s'",
           model_->description().name.c_str(), toString(settings_.formulation), toString(settings_.integrator.type),
           settings_.publish_rate, settings_.real_time_factor, settings_.publish_clock ? ", publishing /clock" : "",
           settings_.lockstep_timeout > 0.0 ? ", in lockstep with its inputs" : "", nh_.getNamespace().c_str());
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
      boundary(lock);
      idle = !run_.integrating();
    }
    ++k;
    if (!real_time && idle)
      sleepUntil(Clock::now() + idle_period);
  }
  spinner.stop();
}

void SimulatorNode::fail(const char* where, const std::string& why)
{
  if (!run_.fail(why))
    return;
  ROS_ERROR(
      "%s: %s failed at t = %.6f s: %s. Paused, still publishing the last good state; call 'reset' or "
      "'set_state' to recover.",
      model_->description().name.c_str(), where, sim_.time(), why.c_str());
}

void SimulatorNode::boundary(std::unique_lock<std::mutex>& lock)
{
  // Nothing that fails here may end the node: whatever throws is handled as an integration failure is (paused, the
  // last good state kept and published, reset or set_state recover).
  const long received = inputs_.received();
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
  if (settings_.lockstep_timeout > 0.0 && run_.integrating() && !awaitInput(lock, received))
    return;  // a reset came in while waiting: publish its state first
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

bool SimulatorNode::awaitInput(std::unique_lock<std::mutex>& lock, long received)
{
  // Only while something publishes inputs: alone, or before its controller connects, the node runs freely.
  if (!inputs_.hasPublishers())
    return true;
  const long step = step_;
  const double t = sim_.time();
  if (!inputs_.waitForInput(lock, received, clockDuration(settings_.lockstep_timeout)) && ros::ok())
  {
    ++lockstep_misses_;
    ROS_WARN_THROTTLE(5.0,
                      "%s: lockstep: no input within %g s (lockstep_timeout) of the sample at t = %.6f s; stepping "
                      "on with the input held (%ld samples unanswered so far)",
                      model_->description().name.c_str(), settings_.lockstep_timeout, t, lockstep_misses_);
  }
  if (step_ != step || sim_.time() != t || !run_.integrating())
    return false;
  try
  {
    inputs_.apply();
  }
  catch (const std::exception& e)
  {
    fail("applying the inputs", e.what());
    return false;
  }
  return true;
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
  joint_states_pub_.publish(jointStateMessage(model_->description(), s, d, now));
  energy_pub_.publish(energyMessage(sim_, d, settings_.frame_id, now));
  if (constraint_forces_pub_.getNumSubscribers() > 0)  // a KKT solve per sample, for listeners only
    constraint_forces_pub_.publish(constraintForcesMessage(sim_, settings_.frame_id, now));

  // With use_robot_state_publisher the launch files turn this off and robot_state_publisher computes the same frames
  // from the URDF.
  if (settings_.publish_tf)
    frames_.publish(s.position, sim_.time(), now);
}

void SimulatorNode::integrateStep()
{
  if (!run_.integrating())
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
  const Dynamics d = sim_.dynamics();
  line << "  E = " << d.kinetic_energy + d.potential_energy << " J";
  if (run_.failed())
    line << "  [integration failed]";
  else if (run_.paused())
    line << "  [paused]";
  ROS_INFO("%s: %s", model_->description().name.c_str(), line.str().c_str());
}

int runSimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const Formulations& models,
                     const NodeSettings& settings)
{
  try
  {
    SimulatorNode node(nh, private_nh, models, settings);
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
