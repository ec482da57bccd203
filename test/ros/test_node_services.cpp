// reset, set_state (good and each kind of bad, singular and non-finite-energy states among them), pause, input_timeout,
// rejected inputs (NaN, wrong length, a non-finite out-of-plane component), an overflowing force, a huge request, and
// recovery from an integrator failure, on the spring pendulum node. It publishes /clock at real time, so joint_states
// stamps are simulation time, and while time stands still (paused, failed) nothing with a repeated stamp goes out:
// the tests see a paused state through get_energy, and tf through a real tf2 listener.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

#include <console_bridge/console.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <geometry_msgs/Vector3.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/integrators/simulation.h"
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
  // Asks a failed node to resume, which it must refuse; returns why.
  std::string refusedResume()
  {
    std_srvs::SetBool resume;
    resume.request.data = false;
    resume = call(kNs + "/pause", resume);
    EXPECT_FALSE(resume.response.success);
    return resume.response.message;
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
  const size_t mark = recorder_->size();
  call<std_srvs::Empty>(kNs + "/reset");
  const auto js = recorder_->nextSince(mark, [](const JointState& s) { return s.header.stamp.isZero(); });
  ASSERT_TRUE(js);
  EXPECT_EQ(stamp(js), 0.0);
  EXPECT_LE((vec(js->position) - settings_.initial.position).norm(), 1e-15);
  EXPECT_LE((vec(js->velocity) - settings_.initial.velocity).norm(), 1e-15);
  EXPECT_LE(vec(js->effort).norm(), 1e-15) << "reset clears the inputs";
  const GetEnergy e = call<GetEnergy>(kNs + "/get_energy");
  EXPECT_EQ(e.response.energy.input_work, 0.0);
  EXPECT_EQ(e.response.energy.action, 0.0);
}

// Under simulated time a paused node publishes no sample whose stamp repeats the last one (tf2 would drop each with
// a TF_REPEATED_DATA warning), while /clock stays at the paused time and the services answer.
TEST_F(NodeServices, PauseFreezesTimeWithoutRepeatingAStamp)
{
  std::mutex clock_mutex;
  std::vector<ros::Time> clock;
  const auto clock_sub = nh_.subscribe<rosgraph_msgs::Clock>("/clock", 1000,
                                                             [&](const rosgraph_msgs::ClockConstPtr& c)
                                                             {
                                                               std::lock_guard<std::mutex> lock(clock_mutex);
                                                               clock.push_back(c->clock);
                                                             });
  ASSERT_TRUE(recorder_->next()) << "running before the pause";
  setPaused(kNs, true);
  ros::WallDuration(0.1).sleep();  // a sample in flight as the pause took effect arrives
  const size_t mark = recorder_->size();
  const auto paused_at = recorder_->last();
  ASSERT_TRUE(paused_at);
  {
    std::lock_guard<std::mutex> lock(clock_mutex);
    clock.clear();
  }
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(recorder_->size(), mark) << "joint states published while time stood still";
  {
    std::lock_guard<std::mutex> lock(clock_mutex);
    EXPECT_GE(clock.size(), 20u) << "/clock goes on while paused";
    for (const ros::Time& c : clock)
      EXPECT_EQ(c, paused_at->header.stamp) << "/clock stays at the paused time";
  }
  const GetEnergy e = call<GetEnergy>(kNs + "/get_energy");
  EXPECT_EQ(e.response.energy.header.stamp, paused_at->header.stamp);
  EXPECT_DOUBLE_EQ(e.response.energy.kinetic,
                   model_->kineticEnergy(State{vec(paused_at->position), vec(paused_at->velocity)}, 0.0));
  setPaused(kNs, false);
  EXPECT_GT(timeAfter(0.3), stamp(paused_at) + 0.1);
  const std::vector<ros::Time> stamps = recorder_->stampsSince(mark);
  for (size_t i = 1; i < stamps.size(); ++i)
    EXPECT_GT(stamps[i], stamps[i - 1]) << "sample " << i << " after resuming";
}

// What a tf2 listener (rviz, tf_echo, any tf2_ros::Buffer) sees of a node paused under simulated time: no
// TF_REPEATED_DATA warning at all (about 200 a second before they were suppressed at the source).
class WarningCounter : public console_bridge::OutputHandler
{
public:
  void log(const std::string& text, console_bridge::LogLevel /*level*/, const char* /*file*/, int /*line*/) override
  {
    if (text.find("TF_REPEATED_DATA") != std::string::npos)
      ++repeated;
  }
  std::atomic<int> repeated{0};
};

TEST_F(NodeServices, TfListenersSeeNoRepeatedDataWhilePaused)
{
  WarningCounter counter;
  console_bridge::useOutputHandler(&counter);
  {
    tf2_ros::Buffer buffer;  // new: holds only what arrives from now on
    tf2_ros::TransformListener listener(buffer);
    ros::WallDuration(0.5).sleep();
    EXPECT_TRUE(buffer.canTransform("world", "bead", ros::Time(0))) << "the listener receives the node's tf";
    setPaused(kNs, true);
    ros::WallDuration(1.0).sleep();
    setPaused(kNs, false);
    ros::WallDuration(0.3).sleep();
  }
  console_bridge::restorePreviousOutputHandler();
  EXPECT_EQ(counter.repeated.load(), 0) << "TF_REPEATED_DATA warnings";
}

TEST_F(NodeServices, SetStateAcceptsAGoodStateAndRefusesBadOnesUntouched)
{
  setPaused(kNs, true);
  SetState::Response r = setState({0.8, -0.2}, {0.1, 0.3});
  EXPECT_TRUE(r.success) << r.message;
  // Paused under simulated time, the state shows in get_energy at once and in joint_states when time moves.
  const State set{Eigen::Vector2d(0.8, -0.2), Eigen::Vector2d(0.1, 0.3)};
  const auto energies = [&]
  {
    const GetEnergy e = call<GetEnergy>(kNs + "/get_energy");
    return Eigen::Vector2d(e.response.energy.kinetic, e.response.energy.potential);
  };
  const Eigen::Vector2d expected(model_->kineticEnergy(set, 0.0), model_->potentialEnergy(set.position, 0.0));
  EXPECT_EQ(energies(), expected);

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
      // r > 0, but r^2 underflows: the mass matrix diag(m, m r^2) is singular in double precision.
      {{1.0e-170, 0.5}, {0.0, 0.0}, "mass matrix"},
      {{5e-324, 0.5}, {0.0, 0.0}, "mass matrix"},
      {{1.0e200, 0.5}, {0.0, 0.0}, "mass matrix"},
      {{0.8, -0.2}, {1e200, 0.0}, "kinetic energy T"},
  };
  for (const auto& b : bad)
  {
    r = setState(b.q, b.qd);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find(b.says), std::string::npos) << "'" << r.message << "' should say '" << b.says << "'";
  }
  EXPECT_EQ(energies(), expected) << "refused states leave the state untouched";

  // The first sample after resuming is one output step integrated from the state that was set.
  const size_t mark = recorder_->size();
  setPaused(kNs, false);
  const auto js = recorder_->nextSince(mark, [](const JointState&) { return true; });
  ASSERT_TRUE(js);
  Simulation offline(model_, settings_.integrator, set);
  offline.advanceTo(1.0 / settings_.publish_rate);
  EXPECT_LE((vec(js->position) - offline.state().position).norm(), 1e-8);
  EXPECT_LE((vec(js->velocity) - offline.state().velocity).norm(), 1e-8);

  // A state where r^2 is not yet subnormal is accepted, and the node lives on whatever the integrator makes of it.
  setPaused(kNs, true);
  r = setState({1.0e-150, 0.5}, {0.0, 0.0});
  EXPECT_TRUE(r.success) << r.message;
  setPaused(kNs, false);
  ros::WallDuration(0.2).sleep();
  const GetEnergy e = call<GetEnergy>(kNs + "/get_energy");
  EXPECT_TRUE(std::isfinite(e.response.energy.total));
}

// A state's request of ten million entries is refused by its size, and deserialising it (on the services' own
// thread) does not hold up the loop: joint states keep coming at about the publish rate.
TEST_F(NodeServices, AHugeRequestIsRefusedWithoutStallingTheLoop)
{
  std::mutex mutex;
  std::vector<ros::WallTime> arrivals;
  const auto sub = nh_.subscribe<JointState>(kNs + "/joint_states", 10000,
                                             [&](const sensor_msgs::JointStateConstPtr&)
                                             {
                                               std::lock_guard<std::mutex> lock(mutex);
                                               arrivals.push_back(ros::WallTime::now());
                                             });
  while (sub.getNumPublishers() == 0)
    ros::Duration(0.05).sleep();
  ros::WallDuration(0.2).sleep();
  const SetState::Response r = setState(std::vector<double>(10000000, 1.0), {0.0, 0.0});
  ros::WallDuration(0.2).sleep();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("position has 10000000 entries, expected 2"), std::string::npos) << r.message;
  std::lock_guard<std::mutex> lock(mutex);
  double gap = 0.0;
  for (size_t i = 1; i < arrivals.size(); ++i)
    gap = std::max(gap, (arrivals[i] - arrivals[i - 1]).toSec());
  EXPECT_LE(gap, 0.3) << "s between joint states around the request (10 ms nominal)";
  RecordProperty("longest_gap_ms", std::to_string(gap * 1e3));
}

// A state is judged under the force held: 1e305 N is a finite Q at r = 1 m, but r F overflows at r = 1e5 m.
TEST_F(NodeServices, ASetStateWhereTheHeldForceOverflowsQIsRefused)
{
  publishForce(1e305, 0.0);
  ros::WallDuration(0.3).sleep();
  const SetState::Response r = setState({1e5, 0.5}, {0.0, 0.0});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("under the inputs held"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("Q_theta is inf"), std::string::npos) << r.message;
  publishForce(0.0, 0.0);
  call<std_srvs::Empty>(kNs + "/reset");
  EXPECT_GT(timeAfter(0.3), 0.1) << "integrating again after reset";
}

// The out-of-plane component of the force has no effect, but a non-finite one is refused like any bad input.
TEST_F(NodeServices, ANonFiniteOutOfPlaneForceIsRefused)
{
  publishForce(1.5, 0.5);
  ASSERT_TRUE(recorder_->next([](const JointState& js) { return effortIs(js, beadForceQ(js, 1.5, 0.5)); }));
  geometry_msgs::Vector3 v;
  v.x = -3.0;
  v.y = kNan;
  v.z = 2.0;
  force_.publish(v);
  ros::WallDuration(0.3).sleep();
  const auto later = recorder_->next();
  ASSERT_TRUE(later);
  EXPECT_TRUE(effortIs(*later, beadForceQ(*later, 1.5, 0.5))) << "effort " << vec(later->effort).transpose();
}

// 1e308 N is finite, so it is accepted, but q'' overflows: the failure says which input made it so (not CVODE's
// "tout too far back").
TEST_F(NodeServices, AnOverflowingForceIsNamedInTheFailure)
{
  publishForce(1e308, 0.0);
  ros::WallDuration(0.5).sleep();
  const std::string why = refusedResume();
  EXPECT_NE(why.find("F_x = 1e+308 N"), std::string::npos) << why;
  EXPECT_EQ(why.find("too far back"), std::string::npos) << why;
  publishForce(0.0, 0.0);
  call<std_srvs::Empty>(kNs + "/reset");
  EXPECT_GT(timeAfter(0.3), 0.1) << "integrating again after reset";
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
  const size_t mark = recorder_->size();
  ros::WallDuration(0.2).sleep();
  EXPECT_EQ(recorder_->size(), mark) << "time stops: nothing new with the same stamp";
  const auto b = recorder_->last();
  ASSERT_TRUE(b);
  for (double x : b->position)
    EXPECT_TRUE(std::isfinite(x));
  const std::string why = refusedResume();
  EXPECT_NE(why.find("cannot resume"), std::string::npos) << why;
  EXPECT_NE(why.find("cvode"), std::string::npos) << why;

  publishForce(0.0, 0.0);
  const SetState::Response r = setState({1.0, 0.1}, {0.0, 0.0});
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_GT(timeAfter(0.3), stamp(b) + 0.1) << "integrating again after set_state";

  publishForce(1e30, 0.0);
  ros::WallDuration(0.5).sleep();
  const size_t stuck = recorder_->size();
  ros::WallDuration(0.2).sleep();
  EXPECT_EQ(recorder_->size(), stuck) << "failed again: time stops";
  call<std_srvs::Empty>(kNs + "/reset");
  EXPECT_GT(timeAfter(0.3), 0.1) << "integrating again after reset";
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "node_services_test", 2);
}
