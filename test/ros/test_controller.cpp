// cart_pendulum_controller in closed loop with the simulator over the topics, on the simulator's clock:
//   balance: from 0.2 rad, |theta| < 0.01 rad within 5 s and held for 10 s more with |x| < 1 m; then a push on
//     generalized_force (0.2 N m on theta for 0.1 s) is rejected: |theta| < 0.01 rad again within 5 s;
//   swing_up: from hanging 0.05 rad off, upright (|theta| < 0.05 rad, held for 5 s) within 20 s;
// and in both, no force on the force topic beyond max_force (5 N), and controller_status with every force. With
// ~lockstep (the simulator's lockstep_timeout, at real_time_factor 0), every force the controller computed from a
// sample acts from the very next output step: the next sample's effort is that force, bit for bit.
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>

#include "lagrangian_sim/ControllerStatus.h"
#include "ros_test_support.h"

using namespace lagrangian_sim::rostesting;

namespace
{
struct Sample
{
  double t, x, theta, effort;
};

class ClosedLoop
{
public:
  ClosedLoop()
  {
    states_ = nh_.subscribe<sensor_msgs::JointState>(
        "/cart_pendulum/joint_states", 1000,
        [this](const sensor_msgs::JointStateConstPtr& m)
        {
          std::lock_guard<std::mutex> lock(mutex_);
          // The controller resets the simulator when it starts (~reset_on_start): keep the run after that.
          if (!samples_.empty() && m->header.stamp.toSec() < samples_.back().t)
          {
            samples_.clear();
            answered_.clear();
          }
          samples_.push_back({m->header.stamp.toSec(), m->position[0],
                              std::atan2(std::sin(m->position[1]), std::cos(m->position[1])), m->effort[0]});
        });
    forces_ = nh_.subscribe<std_msgs::Float64>("/cart_pendulum/force", 1000,
                                               [this](const std_msgs::Float64ConstPtr& m)
                                               {
                                                 std::lock_guard<std::mutex> lock(mutex_);
                                                 max_force_ = std::max(max_force_, std::abs(m->data));
                                                 ++forces_received_;
                                               });
    status_ =
        nh_.subscribe<lagrangian_sim::ControllerStatus>("/cart_pendulum/controller_status", 1000,
                                                        [this](const lagrangian_sim::ControllerStatusConstPtr& m)
                                                        {
                                                          std::lock_guard<std::mutex> lock(mutex_);
                                                          ++statuses_;
                                                          last_action_ = m->action;
                                                          answered_.push_back({m->header.stamp.toSec(), m->force});
                                                        });
    push_ = nh_.advertise<std_msgs::Float64MultiArray>("/cart_pendulum/generalized_force", 1);
  }

  // The subscriptions first: as fast as possible, samples keep arriving while the members are destroyed.
  ~ClosedLoop()
  {
    for (ros::Subscriber* s : {&states_, &forces_, &status_})
      s->shutdown();
  }

  // Waits (wall time bounded) until the simulator's time reaches t in the run with the controller in the loop (as
  // fast as possible, the simulator runs free until the controller is up, and resets).
  bool waitFor(double t, double wall_limit = 120.0)
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wall_limit);
    while (ros::WallTime::now() < deadline)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        // A status or two answering a sample from before the reset may come in first: 100 are this run's.
        if (answered_.size() >= 100 && !samples_.empty() && samples_.back().t >= t)
          return true;
      }
      ros::WallDuration(0.01).sleep();
    }
    return false;
  }

  void push(double q_theta)
  {
    while (push_.getNumSubscribers() == 0)
      ros::WallDuration(0.01).sleep();
    std_msgs::Float64MultiArray m;
    m.data = {0.0, q_theta};
    push_.publish(m);
  }

  // The first time from which |theta| < tolerance holds for every sample up to `until`, in [from, until]; -1 if none.
  double settledAt(double from, double until, double tolerance)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    double settled = -1.0;
    for (const Sample& s : samples_)
    {
      if (s.t < from || s.t > until)
        continue;
      if (std::abs(s.theta) < tolerance)
      {
        if (settled < 0.0)
          settled = s.t;
      }
      else
        settled = -1.0;
    }
    return settled;
  }

  double maxCart(double from, double until)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    double worst = 0.0;
    for (const Sample& s : samples_)
      if (s.t >= from && s.t <= until)
        worst = std::max(worst, std::abs(s.x));
    return worst;
  }

  double maxForce()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return max_force_;
  }
  long statuses()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return statuses_;
  }
  // Of the forces answering the samples of this run, how many act from the next sample on (its effort), and of how
  // many.
  std::pair<long, long> appliedAtTheNextStep()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    long next = 0, total = 0;
    for (const auto& [stamp, force] : answered_)
    {
      const auto later =
          std::upper_bound(samples_.begin(), samples_.end(), stamp, [](double t, const Sample& s) { return t < s.t; });
      if (later == samples_.end())
        continue;  // not yet sampled
      ++total;
      next += later->effort == force ? 1 : 0;
    }
    return {next, total};
  }
  long forces()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return forces_received_;
  }

private:
  ros::NodeHandle nh_;
  ros::Subscriber states_, forces_, status_;
  ros::Publisher push_;
  std::mutex mutex_;
  std::vector<Sample> samples_;
  double max_force_ = 0.0;
  long forces_received_ = 0, statuses_ = 0;
  std::string last_action_;
  std::vector<std::pair<double, double>> answered_;  // (stamp of the sample answered, force)
};

std::string scenario()
{
  std::string s;
  ros::NodeHandle("~").getParam("scenario", s);
  return s;
}

bool flag(const char* name, bool fallback)
{
  bool b = fallback;
  ros::NodeHandle("~").getParam(name, b);
  return b;
}

TEST(Controller, ClosedLoop)
{
  ClosedLoop loop;
  if (scenario() == "balance")
  {
    ASSERT_TRUE(loop.waitFor(15.0));
    const double settled = loop.settledAt(0.0, 15.0, 0.01);
    EXPECT_GE(settled, 0.0) << "never within 0.01 rad and held to t = 15 s";
    EXPECT_LE(settled, 5.0);
    EXPECT_LE(loop.maxCart(0.0, 15.0), 1.0);
    RecordProperty("settled_at", std::to_string(settled));
  }
  if (scenario() == "balance" && flag("push", true))
  {
    // Held for 0.1 s of simulated time as closely as 10 ms polls of wall time allow: at real time.
    loop.push(0.2);
    ASSERT_TRUE(loop.waitFor(15.1));
    loop.push(0.0);
    ASSERT_TRUE(loop.waitFor(22.0));
    const double recovered = loop.settledAt(15.0, 22.0, 0.01);
    EXPECT_GE(recovered, 15.0) << "not recovered from the push by t = 22 s";
    EXPECT_LE(recovered, 20.1);
    RecordProperty("recovered_at", std::to_string(recovered));
  }
  if (scenario() != "balance")
  {
    ASSERT_EQ(scenario(), "swing_up");
    ASSERT_TRUE(loop.waitFor(25.0));
    const double upright = loop.settledAt(0.0, 25.0, 0.05);
    EXPECT_GE(upright, 0.0) << "not upright and held to t = 25 s";
    EXPECT_LE(upright, 20.0);
    RecordProperty("upright_at", std::to_string(upright));
  }
  EXPECT_LE(loop.maxForce(), 5.0 + 1e-12);
  EXPECT_GT(loop.forces(), 100);
  EXPECT_GT(loop.statuses(), 100);
  if (flag("lockstep", false))
  {
    // A miss is a force later than lockstep_timeout (0.1 s of wall time): none on an idle machine.
    const auto [next, total] = loop.appliedAtTheNextStep();
    EXPECT_GT(total, 1000);
    EXPECT_GE(next, total - total / 100) << next << " of " << total << " forces acted from the next step";
    RecordProperty("applied_at_next_step", std::to_string(next) + " of " + std::to_string(total));
  }
  RecordProperty("max_force", std::to_string(loop.maxForce()));

  // A heavier bob through dynamic_reconfigure is a new plant: the controller linearises it again.
  if (scenario() == "balance")
  {
    dynamic_reconfigure::Reconfigure heavier;
    dynamic_reconfigure::DoubleParameter mass;
    mass.name = "bob_mass";
    mass.value = 0.12;
    heavier.request.config.doubles.push_back(mass);
    EXPECT_TRUE(ros::service::call("/cart_pendulum/simulator/set_parameters", heavier));
    ros::WallDuration(1.5).sleep();  // more than one diagnostics period
  }

  // Both nodes on /diagnostics, OK while the loop runs; the controller's status counts the samples it answered.
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> seen;
  std::mutex mutex;
  ros::NodeHandle nh;
  const ros::Subscriber sub =
      nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100,
                                                     [&](const diagnostic_msgs::DiagnosticArrayConstPtr& d)
                                                     {
                                                       std::lock_guard<std::mutex> lock(mutex);
                                                       for (const auto& s : d->status)
                                                         seen[s.name] = s;
                                                     });
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5.0);
  for (size_t n = 0; n < 2 && ros::WallTime::now() < end; ros::WallDuration(0.05).sleep())
  {
    std::lock_guard<std::mutex> lock(mutex);
    n = seen.size();
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(seen.count("cart_pendulum/controller: controller")) << "no controller status on /diagnostics";
  ASSERT_TRUE(seen.count("cart_pendulum/simulator: simulator")) << "no simulator status on /diagnostics";
  const auto& controller = seen["cart_pendulum/controller: controller"];
  EXPECT_EQ(controller.level, diagnostic_msgs::DiagnosticStatus::OK) << controller.message;
  EXPECT_EQ(controller.message.rfind("answering: ", 0), 0u) << controller.message;
  std::string relinearised;
  for (const auto& kv : controller.values)
    if (kv.key == "linearised again after a reconfiguration")
      relinearised = kv.value;
  EXPECT_EQ(relinearised, scenario() == "balance" ? "1" : "0");
  EXPECT_NE(seen["cart_pendulum/simulator: simulator"].level, diagnostic_msgs::DiagnosticStatus::ERROR)
      << seen["cart_pendulum/simulator: simulator"].message;
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "controller_test", 4);
}
