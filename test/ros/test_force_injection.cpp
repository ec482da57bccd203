// A known piecewise-constant force, published to a node running on its own /clock: the recorded
// trajectory equals the engine's offline integration of the same input schedule to 1e-8 (the node and the offline
// run use the same integrator, tolerances and boundaries, so they differ only by rounding).
//
// The node runs at real time: at real_time_factor 0 it outruns the subscriber, and a loaded machine received 28 of
// 300 samples. Any sample dropped in transport is skipped; the comparison uses those received. The force is switched
// while the node is paused, so the step at which it changes is known exactly: the paused step's sample went out with
// the old force (a paused node under simulated time publishes no second sample with the same stamp), get_equations
// shows when the node holds the new one, and the integration from the paused step on uses it.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>

#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
struct Sample
{
  Eigen::VectorXd q, qd, effort;
};

TEST(ForceInjection, TrajectoryMatchesOfflineIntegration)
{
  const std::string ns = "/cart_pendulum", node = "/cart_pendulum/simulator";
  ParameterReader params{ros::NodeHandle(node)};
  const Formulations models = makeFormulations("cart_pendulum", params);
  const NodeSettings settings = settingsOfNode(*models.minimal, node);
  ASSERT_TRUE(settings.publish_clock);
  ASSERT_GT(settings.real_time_factor, 0.0);
  const double dt = 1.0 / settings.publish_rate;

  ros::NodeHandle nh;
  std::mutex mutex;
  std::map<long, Sample> samples;  // by step index t / dt; a paused node repeats a step: keep its latest sample
  bool recording = false;
  const auto sub = nh.subscribe<sensor_msgs::JointState>(
      ns + "/joint_states", 100000,
      [&](const sensor_msgs::JointStateConstPtr& m)
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (recording)
          samples[std::lround(m->header.stamp.toSec() / dt)] =
              Sample{vec(m->position), vec(m->velocity), vec(m->effort)};
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  const auto pub = nh.advertise<std_msgs::Float64>(ns + "/force", 10);
  while (pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0)
    ros::Duration(0.05).sleep();
  const auto latest = [&]
  {
    std::lock_guard<std::mutex> lock(mutex);
    return samples.empty() ? std::make_pair(-1L, std::nan(""))
                           : std::make_pair(samples.rbegin()->first, samples.rbegin()->second.effort[0]);
  };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  const auto waitUntil = [&](auto pred)
  {
    while (!pred(latest()) && ros::WallTime::now() < deadline)
      ros::WallDuration(0.001).sleep();
    return pred(latest());
  };
  const auto publish = [&](double force)
  {
    std_msgs::Float64 f;
    f.data = force;
    pub.publish(f);
  };
  // Whether the node holds `force` now: get_equations evaluates Q at its state and held input.
  const auto holds = [&](double force)
  {
    while (ros::WallTime::now() < deadline)
    {
      const auto eq = call<GetEquations>(ns + "/get_equations");
      if (!eq.response.generalized_force.empty() && eq.response.generalized_force[0] == force)
        return true;
      ros::WallDuration(0.002).sleep();
    }
    return false;
  };

  // Reset while paused: t = 0. F = 2 N takes effect at step 0; run to t >= 1 s; pause; F = -1.5 N takes effect at
  // the paused step; run to t >= 3 s.
  setPaused(ns, true);
  call<std_srvs::Empty>(ns + "/reset");
  ros::WallDuration(0.3).sleep();  // messages from before the reset drain
  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = true;
  }
  publish(2.0);
  ASSERT_TRUE(holds(2.0));
  setPaused(ns, false);
  ASSERT_TRUE(waitUntil([&](auto s) { return s.first * dt >= 1.0; }));
  setPaused(ns, true);
  ros::WallDuration(0.1).sleep();
  const long switch_step = latest().first;
  publish(-1.5);
  ASSERT_TRUE(holds(-1.5));
  setPaused(ns, false);
  ASSERT_TRUE(waitUntil([&](auto s) { return s.first * dt >= 3.0; })) << "the node did not reach t = 3 s";
  setPaused(ns, true);
  ros::WallDuration(0.2).sleep();

  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [k, s] : samples)
    ASSERT_EQ(s.effort[0], k <= switch_step ? 2.0 : -1.5) << "step " << k;

  // Offline: the same model, formulation, integrator, initial state and schedule, advanced to the same boundaries.
  Simulation offline(models, settings.formulation, settings.integrator, settings.initial);
  const long n = samples.rbegin()->first;
  double worst = 0.0;
  for (long k = 0; k <= n; ++k)
  {
    offline.setInput(Input{Eigen::VectorXd::Constant(1, k < switch_step ? 2.0 : -1.5), Eigen::VectorXd()});
    const auto it = samples.find(k);
    if (it != samples.end())
    {
      worst = std::max(worst, (it->second.q - offline.state().position).lpNorm<Eigen::Infinity>());
      worst = std::max(worst, (it->second.qd - offline.state().velocity).lpNorm<Eigen::Infinity>());
    }
    offline.advanceTo(static_cast<double>(k + 1) * dt);
  }
  EXPECT_GE(samples.size(), 30u) << "too few samples received to compare";
  EXPECT_LE(worst, 1e-8) << samples.size() << " of " << n + 1 << " samples, force switched at t = " << switch_step * dt
                         << " s";
  std::ostringstream shown;
  shown << worst;
  RecordProperty("max_deviation", shown.str());
  RecordProperty("samples_compared", std::to_string(samples.size()));
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "force_injection_test", 2);
}
