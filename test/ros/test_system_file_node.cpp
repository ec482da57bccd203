// The generic node (lagrangian_node) on a system file: its interface names come from the file (joint_states with
// the file's coordinates, a tf frame per particle at r_i(q)), a parameter given as a private parameter overrides the
// file's value, and its trajectory under an input schedule (published on `force`, one Float64MultiArray in the
// file's input order) equals the offline engine's integration of the same compiled model, bit for bit: the node and
// the offline run take the same steps on the same equations. The schedule is switched while the node is paused, so
// the step at which it changes is known exactly (as in test_force_injection).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/ros/node_main.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
const std::string kNs = "/double_pendulum", kNode = "/double_pendulum/simulator";

// The node's model, rebuilt here the way the node builds it: the file its ~system_file names, with the private
// parameters over the file's values.
std::shared_ptr<const CompiledModel> modelOfFileNode()
{
  ParameterReader params{ros::NodeHandle(kNode)};
  SystemFile file = readSystemFile(resolvePackageUrl(params.text("system_file", "")));
  readParameterValues(file, params);
  return compileSystemModel(file);
}

TEST(SystemFileNode, NamesAndFramesComeFromTheFile)
{
  const auto model = modelOfFileNode();
  const auto js = waitFor<sensor_msgs::JointState>(kNs + "/joint_states");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->name, (std::vector<std::string>{"theta1", "theta2"}));
  // The overridden mass is the node's: M_11 = (m1 + m2) l1^2 = 2.5 at any state.
  const auto eq = call<GetEquations>(kNs + "/get_equations");
  ASSERT_EQ(eq.response.mass_matrix.size(), 4u);
  EXPECT_NEAR(eq.response.mass_matrix[0], 2.5, 1e-12);
  EXPECT_EQ(eq.response.system, "double_pendulum");
  EXPECT_FALSE(eq.response.equations.empty());
  // tf: bob1 and bob2 under world at r_i(q) of the joint state with the same stamp (x, z = the notes' x, y).
  StampedFrames recorder(kNs);
  const auto samples = recorder.complete({"bob1", "bob2"}, 20);
  ASSERT_GE(samples.size(), 20u) << "joint states and tf frames with the same stamps";
  double worst = 0.0;
  for (const auto& [stamp, sample] : samples)
  {
    const auto r = model->particlePositions(sample.q);
    for (const auto& [name, i] : std::map<std::string, int>{{"bob1", 0}, {"bob2", 1}})
    {
      const auto& t = sample.frames.at(name);
      EXPECT_EQ(t.header.frame_id, "world");
      worst = std::max({worst, std::abs(t.transform.translation.x - r[i].x), std::abs(t.transform.translation.y),
                        std::abs(t.transform.translation.z - r[i].y)});
    }
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(SystemFileNode, TrajectoryMatchesOfflineIntegrationBitForBit)
{
  const auto model = modelOfFileNode();
  const NodeSettings settings = settingsOfNode(*model, kNode);
  ASSERT_TRUE(settings.publish_clock);
  const double dt = 1.0 / settings.publish_rate;

  ros::NodeHandle nh;
  StepRecorder recorder(kNs, dt);
  const auto pub = nh.advertise<std_msgs::Float64MultiArray>(kNs + "/force", 10);
  while (pub.getNumSubscribers() == 0 || !recorder.connected())
    ros::Duration(0.05).sleep();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  const auto publish = [&](double tau1, double push)
  {
    std_msgs::Float64MultiArray m;
    m.data = {tau1, push};
    pub.publish(m);
  };
  // get_equations evaluates Q at the node's state and held input: Q_theta1 = tau1 + push l1 cos(theta1), with l1 = 1
  // and theta1 that of the paused step (its sample is the last one received).
  const auto holds = [&](double tau1, double push, double theta1)
  {
    return untilGeneralizedForce(kNs, deadline,
                                 [&](const std::vector<double>& q) {
                                   return q.size() == 2 && std::abs(q[0] - (tau1 + push * std::cos(theta1))) < 1e-12;
                                 });
  };

  recordFromReset(kNs, recorder);
  publish(0.5, 0.0);
  ASSERT_TRUE(holds(0.5, 0.0, 0.0));
  setPaused(kNs, false);
  ASSERT_TRUE(recorder.waitUntil(1.0, deadline));
  setPaused(kNs, true);
  ros::WallDuration(0.1).sleep();
  const long switch_step = recorder.latest();
  publish(-0.3, 1.0);
  ASSERT_TRUE(holds(-0.3, 1.0, recorder.last().q[0]));
  setPaused(kNs, false);
  ASSERT_TRUE(recorder.waitUntil(2.5, deadline)) << "the node did not reach t = 2.5 s";
  setPaused(kNs, true);
  ros::WallDuration(0.2).sleep();

  const OfflineComparison c = compareWithOffline(recorder.samples(), model, settings,
                                                 [&](long k)
                                                 {
                                                   const bool first = k < switch_step;
                                                   Eigen::VectorXd u(2);
                                                   u << (first ? 0.5 : -0.3), (first ? 0.0 : 1.0);
                                                   return Input{u, Eigen::VectorXd()};
                                                 });
  EXPECT_GE(c.compared, 30) << "too few samples received to compare";
  EXPECT_EQ(c.worst, 0.0) << c.compared << " of " << recorder.latest() + 1
                          << " samples, input switched at t = " << switch_step * dt << " s, first deviation at step "
                          << c.first_deviation;
  EXPECT_GT(std::abs(recorder.last().q[1] - settings.initial.position[1]), 1e-3);  // it moved
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "system_file_node_test", 2);
}
