// reset, set_state (good and each kind of bad), pause, input_timeout, rejected inputs (NaN, wrong length) and
// recovery from an integrator failure, on the spring pendulum node. It publishes /clock at real time, so joint_states
// stamps are simulation time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include <geometry_msgs/Vector3.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/SetState.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;
using sensor_msgs::JointState;

namespace
{
const std::string kNs = "/spring_pendulum";
const double kNan = std::numeric_limits<double>::quiet_NaN();

// Q of a bead force (F_x, F_y) at q = (r, theta): Q_r = F . e_r, Q_theta = F . (r e_theta) (notes' virtual work).
Eigen::Vector2d beadForceQ(const JointState& js, double fx, double fy)
{
  const double r = js.position[0], th = js.position[1];
  return {fx * std::sin(th) - fy * std::cos(th), r * (fx * std::cos(th) + fy * std::sin(th))};
}
bool effortIs(const JointState& js, const Eigen::Vector2d& q)
{
  return (vec(js.effort) - q).lpNorm<Eigen::Infinity>() < 1e-12;
}
double stamp(const sensor_msgs::JointStateConstPtr& js)
{
  return js ? js->header.stamp.toSec() : NAN;
}

class NodeServices : public ::testing::Test
{
protected:
  void SetUp() override
  {
    model_ = modelOfNode("spring_pendulum", kNs + "/simulator");
    settings_ = settingsOfNode(*model_, kNs + "/simulator");
    recorder_ = std::make_unique<JointStateRecorder>(kNs);
    force_ = nh_.advertise<geometry_msgs::Vector3>(kNs + "/force", 10);
    generalized_ = nh_.advertise<std_msgs::Float64MultiArray>(kNs + "/generalized_force", 10);
    while (force_.getNumSubscribers() == 0 || generalized_.getNumSubscribers() == 0 || !recorder_->connected())
      ros::Duration(0.05).sleep();
    call<std_srvs::Empty>(kNs + "/reset");
    setPaused(kNs, false);
  }

  void publishForce(double x, double z)
  {
    geometry_msgs::Vector3 v;
    v.x = x;
    v.z = z;
    force_.publish(v);
  }
  SetState::Response setState(std::vector<double> q, std::vector<double> qd)
  {
    SetState srv;
    srv.request.position = q;
    srv.request.velocity = qd;
    return call(kNs + "/set_state", srv).response;
  }
  // The simulation time of a sample published after `wall` seconds from now.
  double timeAfter(double wall)
  {
    ros::WallDuration(wall).sleep();
    return stamp(recorder_->next());
  }

  ros::NodeHandle nh_;
  ros::Publisher force_, generalized_;
  std::unique_ptr<JointStateRecorder> recorder_;
  std::shared_ptr<const Model> model_;
  NodeSettings settings_;
};

TEST_F(NodeServices, ResetReturnsToTheInitialStateAtTimeZero)
{
  publishForce(1.0, 0.0);
  ASSERT_GT(timeAfter(0.5), 0.3);
  setPaused(kNs, true);
  call<std_srvs::Empty>(kNs + "/reset");
  const auto js = recorder_->next();
  ASSERT_TRUE(js);
  EXPECT_EQ(stamp(js), 0.0);
  EXPECT_LE((vec(js->position) - settings_.initial.position).norm(), 1e-15);
  EXPECT_LE((vec(js->velocity) - settings_.initial.velocity).norm(), 1e-15);
  EXPECT_LE(vec(js->effort).norm(), 1e-15) << "reset clears the inputs";
  const GetEnergy e = call<GetEnergy>(kNs + "/get_energy");
  EXPECT_EQ(e.response.energy.input_work, 0.0);
  EXPECT_EQ(e.response.energy.action, 0.0);
}

TEST_F(NodeServices, PauseFreezesTimeAndStatePublishingGoesOn)
{
  setPaused(kNs, true);
  const auto a = recorder_->next();
  ros::WallDuration(0.3).sleep();
  const auto b = recorder_->next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->header.stamp, b->header.stamp);
  EXPECT_EQ(a->position, b->position);
  setPaused(kNs, false);
  EXPECT_GT(timeAfter(0.3), stamp(b) + 0.1);
}

TEST_F(NodeServices, SetStateAcceptsAGoodStateAndRefusesBadOnesUntouched)
{
  setPaused(kNs, true);
  SetState::Response r = setState({0.8, -0.2}, {0.1, 0.3});
  EXPECT_TRUE(r.success) << r.message;
  auto js = recorder_->next();
  ASSERT_TRUE(js);
  EXPECT_EQ(js->position, (std::vector<double>{0.8, -0.2}));
  EXPECT_EQ(js->velocity, (std::vector<double>{0.1, 0.3}));

  const struct
  {
    std::vector<double> q, qd;
    const char* says;
  } bad[] = {
      {{0.8}, {0.1, 0.3}, "position has 1 entries, expected 2"},
      {{0.8, -0.2}, {0.1, 0.3, 0.0}, "velocity has 3 entries, expected 2"},
      {{kNan, -0.2}, {0.1, 0.3}, "position of 'r' is nan"},
      {{0.8, -0.2}, {0.1, INFINITY}, "velocity of 'theta' is inf"},
      {{-0.5, 0.0}, {0.0, 0.0}, "r = -0.5 m"},
      {{0.0, 0.0}, {0.0, 0.0}, "r > 0"},
  };
  for (const auto& b : bad)
  {
    r = setState(b.q, b.qd);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find(b.says), std::string::npos) << "'" << r.message << "' should say '" << b.says << "'";
  }
  js = recorder_->next();
  ASSERT_TRUE(js);
  EXPECT_EQ(js->position, (std::vector<double>{0.8, -0.2})) << "refused states leave the state untouched";
  EXPECT_EQ(js->velocity, (std::vector<double>{0.1, 0.3}));
}

TEST_F(NodeServices, RejectedInputsKeepThePreviousOne)
{
  publishForce(2.0, -1.0);
  const auto on = recorder_->next([](const JointState& js) { return effortIs(js, beadForceQ(js, 2.0, -1.0)); });
  ASSERT_TRUE(on);
  publishForce(kNan, 0.0);
  std_msgs::Float64MultiArray wrong;
  wrong.data = {1.0, 2.0, 3.0};
  generalized_.publish(wrong);
  // 0.3 s later (well inside the 2 s input timeout) the same force is still in effect and time goes on.
  ros::WallDuration(0.3).sleep();
  const auto later = recorder_->next();
  ASSERT_TRUE(later);
  EXPECT_GT(stamp(later), stamp(on) + 0.2);
  EXPECT_TRUE(effortIs(*later, beadForceQ(*later, 2.0, -1.0))) << "effort " << vec(later->effort).transpose();

  // A right-length generalised force is added to Q.
  std_msgs::Float64MultiArray good;
  good.data = {0.25, -0.5};
  generalized_.publish(good);
  EXPECT_TRUE(recorder_->next([](const JointState& js)
                              { return effortIs(js, beadForceQ(js, 2.0, -1.0) + Eigen::Vector2d(0.25, -0.5)); }));
}

// input_timeout is 2 s of simulated time in the launch file: one message's force falls back to zero 2 s after the
// boundary where it took effect, at the first boundary past that (so held 2 s plus at most one output step).
TEST_F(NodeServices, InputTimeoutFallsBackToZero)
{
  ASSERT_EQ(settings_.input_timeout, 2.0);
  publishForce(3.0, 0.0);
  const auto on = recorder_->next([](const JointState& js) { return vec(js.effort).norm() > 0.0; });
  const auto off = recorder_->next([](const JointState& js) { return vec(js.effort).norm() == 0.0; });
  ASSERT_TRUE(on && off);
  const double held = stamp(off) - stamp(on);
  EXPECT_GE(held, 2.0 - 1e-9);
  EXPECT_LE(held, 2.0 + 1.0 / settings_.publish_rate + 1e-9);
}

// A force of 1e30 N defeats CVODE's error test at once: the node pauses itself, keeps publishing the last good
// state and serving, refuses to resume, and recovers by set_state (and by reset).
TEST_F(NodeServices, IntegratorFailurePausesAndSetStateOrResetRecovers)
{
  publishForce(1e30, 0.0);
  ros::WallDuration(0.5).sleep();
  const auto a = recorder_->next();
  ros::WallDuration(0.2).sleep();
  const auto b = recorder_->next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->header.stamp, b->header.stamp) << "time stops";
  EXPECT_EQ(a->position, b->position);
  for (double x : b->position)
    EXPECT_TRUE(std::isfinite(x));
  std_srvs::SetBool resume;
  resume.request.data = false;
  resume = call(kNs + "/pause", resume);
  EXPECT_FALSE(resume.response.success);
  EXPECT_NE(resume.response.message.find("cannot resume"), std::string::npos) << resume.response.message;
  EXPECT_NE(resume.response.message.find("cvode"), std::string::npos) << resume.response.message;

  publishForce(0.0, 0.0);
  const SetState::Response r = setState({1.0, 0.1}, {0.0, 0.0});
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_GT(timeAfter(0.3), stamp(b) + 0.1) << "integrating again after set_state";

  publishForce(1e30, 0.0);
  const double stuck = timeAfter(0.5);
  EXPECT_EQ(timeAfter(0.2), stuck);
  call<std_srvs::Empty>(kNs + "/reset");
  EXPECT_GT(timeAfter(0.3), 0.1) << "integrating again after reset";
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "node_services_test", 2);
}
