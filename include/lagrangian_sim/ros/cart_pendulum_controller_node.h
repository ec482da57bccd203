// The cart pendulum's controller: a client of the cart_pendulum simulator, like any user's controller. It linearises
// the simulator at the upright equilibrium through its linearize service (again after the simulator's time goes back,
// i.e. after a reset, when its parameters may have changed, and when simulator/parameter_updates says it was
// reconfigured), computes the LQR gain, and sends one force per joint_states sample: LQR within the capture region,
// energy pumping (or nothing, in balance mode) outside it.
// Relative names: run it in the simulator's namespace. Wall-clock staleness of joint_states is reported. With
// ~reset_on_start it resets the simulator once it is ready, so that a run starts with the controller in the loop.
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <boost/make_shared.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/Config.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Empty.h>

#include "lagrangian_sim/ControllerStatus.h"
#include "lagrangian_sim/Linearize.h"
#include "lagrangian_sim/control/cart_pendulum_controller.h"
#include "lagrangian_sim/ros/parameter_reader.h"

namespace lagrangian_sim
{
/// The controller, in a process of its own (cart_pendulum_controller) or a nodelet manager
/// (lagrangian_sim/CartPendulumController). Its callbacks are served by whoever spins nh's queue. Throws
/// std::invalid_argument on a bad parameter.
class CartPendulumControllerNode
{
public:
  CartPendulumControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
      : nh_(nh), diagnostics_(nh, private_nh, private_nh.getNamespace())
  {
    ParameterReader params(private_nh);
    const auto weights = params.numbers("q_weights", {10.0, 100.0, 1.0, 1.0}, 4, "(x, theta, x_dot, theta_dot)");
    settings_.q_weights = Eigen::Vector4d(weights[0], weights[1], weights[2], weights[3]);
    settings_.r_weight = params.number("r_weight", settings_.r_weight, "1/N^2");
    settings_.max_force = params.number("max_force", settings_.max_force, "N");
    const std::string mode = params.text("mode", toString(settings_.mode));
    try
    {
      settings_.mode = parseControlMode(mode);
    }
    catch (const std::invalid_argument&)
    {
      throw std::invalid_argument("parameter '" + params.fullName("mode") + "' must be 'balance' or 'swing_up', got '" +
                                  mode + "'");
    }
    settings_.capture_angle = params.number("capture_angle", settings_.capture_angle, "rad");
    settings_.capture_rate = params.number("capture_rate", settings_.capture_rate, "rad/s");
    settings_.swing_gain = params.number("swing_gain", settings_.swing_gain, "(m/s^2)/J");
    settings_.centering_gain = params.number("centering_gain", settings_.centering_gain, "1/s");
    const bool reset_on_start = params.boolean("reset_on_start", false);
    stale_timeout_ = params.number("stale_timeout", 0.5, "wall s");
    if (!(stale_timeout_ > 0.0) || !std::isfinite(stale_timeout_))
      throw std::invalid_argument("parameter '" + params.fullName("stale_timeout") + "' must be positive, got " +
                                  std::to_string(stale_timeout_));
    for (const auto& name : params.unread())
      ROS_WARN("cart_pendulum_controller: parameter '%s' is set but not used", name.c_str());
    names_ = params.fullName("");
    configure();  // the settings are judged with the plant, where the LQR is solved
    // Who connects to the force topic is recorded on a queue of its own, served while the constructor waits below
    // (the global queue is not served before ros::spin: a joint_states sample handled then would be answered).
    ros::AdvertiseOptions force_options = ros::AdvertiseOptions::create<std_msgs::Float64>(
        "force", 1, [this](const ros::SingleSubscriberPublisher& s) { force_readers_.insert(s.getSubscriberName()); },
        ros::SubscriberStatusCallback(), ros::VoidConstPtr(), &connections_);
    force_ = nh_.advertise(force_options);
    status_ = nh_.advertise<ControllerStatus>("controller_status", 10);
    // A reconfigured simulator (a heavier bob, say) is a new plant: linearise it again.
    parameter_updates_ =
        nh_.subscribe("simulator/parameter_updates", 1, &CartPendulumControllerNode::onParameterUpdate, this);
    states_ = nh_.subscribe("joint_states", 1, &CartPendulumControllerNode::onState, this,
                            ros::TransportHints().tcpNoDelay());
    watchdog_ =
        nh_.createWallTimer(ros::WallDuration(stale_timeout_ / 5), &CartPendulumControllerNode::onWatchdog, this);
    // On /diagnostics: OK while answering samples, WARN when they stopped (~stale_timeout) or none came yet.
    diagnostics_.setHardwareID("none");
    diagnostics_.add("controller", this, &CartPendulumControllerNode::diagnose);
    diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(1.0),
                                             [this](const ros::WallTimerEvent&) { diagnostics_.force_update(); });
    if (reset_on_start)
    {
      // The simulator ran while this node started (a pendulum 0.2 rad from upright falls out of reach in 0.3 s):
      // start it over from its initial state with the controller in the loop, once the simulator itself is connected
      // to the force topic. Any subscriber would not do: another reader of the topic (rostopic echo, a test)
      // connected first, the simulator would run on without the controller, and out of lockstep, until its own
      // connection came (a force published before that is lost).
      const std::string reset = nh_.resolveName("reset");
      const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
      std::string simulator;
      while (ros::ok() && ros::WallTime::now() < deadline)
      {
        connections_.callAvailable();
        if (simulator.empty())
          simulator = serviceProvider(reset);
        if (!simulator.empty() && force_readers_.count(simulator) && states_.getNumPublishers() > 0)
          break;
        ros::WallDuration(0.01).sleep();
      }
      if (simulator.empty() || !force_readers_.count(simulator))
        ROS_WARN(
            "cart_pendulum_controller: ~reset_on_start: the node providing %s (%s) is not connected to %s "
            "after 10 s; resetting it anyway",
            reset.c_str(), simulator.empty() ? "none found" : simulator.c_str(), force_.getTopic().c_str());
      std_srvs::Empty srv;
      reset_called_ = ros::Time::now();
      if (!ros::service::call(reset, srv))
        throw std::runtime_error("~reset_on_start: the call to " + reset + " failed");
      own_reset_ = true;
      own_reset_done_ = ros::WallTime::now();
      ROS_INFO("cart_pendulum_controller: reset the simulator to start with the controller in the loop");
    }
    connections_.disable();  // served no more: later connections are not recorded
    ROS_INFO("cart_pendulum_controller: mode %s, LQR gain K = [%g, %g, %g, %g], |F| <= %g N", toString(settings_.mode),
             controller_->gain()[0], controller_->gain()[1], controller_->gain()[2], controller_->gain()[3],
             settings_.max_force);
  }

private:
  // The node providing `service`, from the master's system state ("" if none, or the master does not answer).
  static std::string serviceProvider(const std::string& service)
  {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", args, result, payload, false) || payload.size() < 3)
      return "";
    XmlRpc::XmlRpcValue& services = payload[2];  // [[name, [node, ...]], ...]
    for (int i = 0; i < services.size(); ++i)
      if (static_cast<std::string>(services[i][0]) == service && services[i][1].size() > 0)
        return static_cast<std::string>(services[i][1][0]);
    return "";
  }

  // linearize at rest upright, with no input: A and B's force column.
  void configure()
  {
    const std::string service = nh_.resolveName("linearize");
    while (ros::ok() && !ros::service::waitForService(service, ros::Duration(5.0)))
      ROS_INFO("cart_pendulum_controller: waiting for the simulator's service %s", service.c_str());
    Linearize srv;
    srv.request.position = {0.0, 0.0};
    srv.request.velocity = {0.0, 0.0};
    srv.request.input = {0.0, 0.0, 0.0};
    if (!ros::service::call(service, srv))
      throw std::runtime_error("the call to " + service + " failed");
    if (!srv.response.success)
      throw std::runtime_error(service + ": " + srv.response.message);
    if (srv.response.a.size() != 16 || srv.response.b.size() != 12)
      throw std::runtime_error(service + " is not a cart pendulum's: A has " + std::to_string(srv.response.a.size()) +
                               " entries and B " + std::to_string(srv.response.b.size()) + ", expected 16 and 12");
    Eigen::MatrixXd a(4, 4);
    Eigen::VectorXd b(4);
    for (int i = 0; i < 4; ++i)
    {
      for (int j = 0; j < 4; ++j)
        a(i, j) = srv.response.a[i * 4 + j];
      b[i] = srv.response.b[i * 3];  // the force column
    }
    try
    {
      controller_ = std::make_unique<CartPendulumController>(settings_, a, b);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument("parameters of " + names_ + ": " + e.what());
    }
  }

  void onParameterUpdate(const dynamic_reconfigure::ConfigConstPtr& config)
  {
    std::map<std::string, double> values;
    for (const auto& p : config->doubles)
      values[p.name] = p.value;
    const bool first = simulator_parameters_.empty();
    if (values == simulator_parameters_)
      return;
    simulator_parameters_ = values;
    if (first)
      return;  // the configuration the plant was linearised with
    ROS_INFO("cart_pendulum_controller: the simulator was reconfigured: linearising again");
    try
    {
      configure();
      ++relinearisations_;
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("cart_pendulum_controller: %s; keeping the previous gain", e.what());
    }
    controller_->restart();
  }

  void onState(const sensor_msgs::JointStateConstPtr& msg)
  {
    last_state_ = ros::WallTime::now();
    if (stale_)
    {
      stale_ = false;
      ROS_INFO("cart_pendulum_controller: joint_states resumed; publishing force again");
    }
    if (msg->position.size() != 2 || msg->velocity.size() != 2)
    {
      ROS_WARN_THROTTLE(5.0,
                        "cart_pendulum_controller: joint_states with %zu positions and %zu velocities ignored: "
                        "expected the cart pendulum's 2 (x, theta)",
                        msg->position.size(), msg->velocity.size());
      return;
    }
    if (own_reset_)
    {
      // After its own reset this node answers no sample from before it. One may still be queued (it did not spin
      // while it called reset) or in flight; answered, it would count in lockstep as the answer to the first sample
      // after the reset, and every later answer would act one sample late. A sample is from after the reset when
      // the simulator's time went back, or is 0 (the reset state under /clock), or is stamped after the call
      // (wall-clock stamps); after ~stale_timeout the filter ends whatever comes.
      const bool after = msg->header.stamp < last_stamp_ || msg->header.stamp.isZero() ||
                         (!ros::Time::isSimTime() && msg->header.stamp >= reset_called_) ||
                         (ros::WallTime::now() - own_reset_done_).toSec() > stale_timeout_;
      last_stamp_ = msg->header.stamp;
      if (!after)
        return;
      own_reset_ = false;  // the same simulator, the same parameters: nothing to linearise again
    }
    else if (msg->header.stamp < last_stamp_)
    {
      ROS_INFO("cart_pendulum_controller: the simulator's time went back (a reset): linearising again");
      try
      {
        configure();
      }
      catch (const std::exception& e)
      {
        ROS_ERROR("cart_pendulum_controller: %s; keeping the previous gain", e.what());
      }
      controller_->restart();
    }
    last_stamp_ = msg->header.stamp;
    const Eigen::Vector4d x(msg->position[0], msg->position[1], msg->velocity[0], msg->velocity[1]);
    const CartPendulumController::Command c = controller_->update(x);
    if (c.action == ControlAction::kIdle && !said_idle_)
      ROS_WARN(
          "cart_pendulum_controller: theta = %.3f rad, theta' = %.3f rad/s is outside the capture region "
          "(|theta| < %g rad, |theta'| < %g rad/s) and swing-up is off (~mode balance): sending zero force",
          std::atan2(std::sin(x[1]), std::cos(x[1])), x[3], settings_.capture_angle, settings_.capture_rate);
    said_idle_ = c.action == ControlAction::kIdle;
    ++answered_;
    saturated_ += c.saturated ? 1 : 0;
    last_force_ = c.force;
    last_action_ = c.action;
    const auto f = boost::make_shared<std_msgs::Float64>();  // in one nodelet manager: passed, not serialised
    f->data = c.force;
    force_.publish(f);
    ControllerStatus s;
    s.header.stamp = msg->header.stamp;
    s.mode = toString(settings_.mode);
    s.action = toString(c.action);
    s.force = c.force;
    s.saturated = c.saturated;
    s.theta = std::atan2(std::sin(x[1]), std::cos(x[1]));
    s.energy_error = c.energy_error;
    status_.publish(s);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
  {
    using diagnostic_msgs::DiagnosticStatus;
    if (answered_ == 0)
      status.summary(DiagnosticStatus::WARN, "waiting for joint_states");
    else if (stale_)
      status.summaryf(DiagnosticStatus::WARN, "no joint_states for %g s (stale_timeout): sending no force",
                      stale_timeout_);
    else
      status.summary(DiagnosticStatus::OK, std::string("answering: ") + toString(last_action_));
    status.add("mode", toString(settings_.mode));
    status.add("samples answered", answered_);
    status.add("saturated", saturated_);
    status.add("last force (N)", last_force_);
    const Eigen::RowVector4d& k = controller_->gain();
    status.addf("LQR gain K", "[%g, %g, %g, %g]", k[0], k[1], k[2], k[3]);
    status.add("max_force (N)", settings_.max_force);
    status.add("linearised again after a reconfiguration", relinearisations_);
  }

  void onWatchdog(const ros::WallTimerEvent&)
  {
    if (!stale_ && !last_state_.isZero() && (ros::WallTime::now() - last_state_).toSec() > stale_timeout_)
    {
      stale_ = true;
      ROS_WARN(
          "cart_pendulum_controller: no joint_states for %g wall s (~stale_timeout): no force is sent until "
          "they resume",
          stale_timeout_);
    }
  }

  ros::NodeHandle nh_;
  CartPendulumControllerSettings settings_;
  std::unique_ptr<CartPendulumController> controller_;
  double stale_timeout_ = 0.5;
  std::string names_;
  ros::CallbackQueue connections_;       // the force topic's connections, served while starting
  std::set<std::string> force_readers_;  // the nodes connected to the force topic (while starting)
  ros::Publisher force_, status_;
  ros::Subscriber states_;
  ros::WallTimer watchdog_;
  ros::WallTime last_state_;
  ros::Time last_stamp_, reset_called_;
  ros::WallTime own_reset_done_;
  bool stale_ = false, said_idle_ = false, own_reset_ = false;
  long answered_ = 0, saturated_ = 0, relinearisations_ = 0;
  ros::Subscriber parameter_updates_;
  std::map<std::string, double> simulator_parameters_;  // the simulator's numbers as last published
  double last_force_ = 0.0;
  ControlAction last_action_ = ControlAction::kIdle;
  diagnostic_updater::Updater diagnostics_;
  ros::WallTimer diagnostics_timer_;
};
}  // namespace lagrangian_sim
