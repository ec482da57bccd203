// robot_state_publisher with the generated URDF gives the node's own frames: for each system, at random states set
// on both instances (paused), every frame in world and in its parent agrees to 1e-9 (translation, m; rotation
// matrix, Frobenius), the frame trees have the same parents, and in use_robot_state_publisher mode only
// robot_state_publisher broadcasts the system's frames.
#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "lagrangian_sim/SetState.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
constexpr double kTol = 1e-9;
constexpr int kStates = 5;

// Who broadcast each child frame, on /tf and /tf_static.
class Broadcasters
{
public:
  Broadcasters()
  {
    for (const char* topic : {"/tf", "/tf_static"})
      subs_.push_back(nh_.subscribe(topic, 1000, &Broadcasters::record, this));
  }
  std::set<std::string> of(const std::string& frame)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return by_frame_[frame];
  }

private:
  // A MessageEvent callback: it carries the publisher's name.
  using Event = ros::MessageEvent<const tf2_msgs::TFMessage>;
  void record(const Event& e)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& t : e.getMessage()->transforms)
      by_frame_[t.child_frame_id].insert(e.getPublisherName());
  }

  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::map<std::string, std::set<std::string>> by_frame_;
};

// The joint state a paused node publishes once it holds q (its stamp is the stamp of the tf that goes with it).
sensor_msgs::JointStateConstPtr jointStateAt(const std::string& ns, const Eigen::VectorXd& q)
{
  for (int i = 0; i < 200; ++i)
  {
    const auto js = waitFor<sensor_msgs::JointState>(ns + "/joint_states");
    if (js && (vec(js->position) - q).norm() == 0.0)
      return js;
  }
  ADD_FAILURE() << ns << " never published q = " << q.transpose();
  return nullptr;
}

void setState(const std::string& ns, const Eigen::VectorXd& q, const Eigen::VectorXd& qd)
{
  SetState srv;
  srv.request.position.assign(q.data(), q.data() + q.size());
  srv.request.velocity.assign(qd.data(), qd.data() + qd.size());
  srv = call(ns + "/set_state", srv);
  ASSERT_TRUE(srv.response.success) << ns << ": " << srv.response.message;
}

void compareSystem(const std::string& system, tf2_ros::Buffer& buffer, Broadcasters& broadcasters)
{
  const std::string rsp_ns = "/" + system, node_ns = "/" + system + "_reference";
  const auto model = modelOfNode(system, rsp_ns + "/simulator");
  const SystemDescription& d = model->description();
  const auto parents = frameParents(d.name, d.frames, model->coordinateCount(), static_cast<int>(d.particles.size()));
  std::mt19937_64 rng(std::hash<std::string>()(system));
  // Both broadcasters connected to this listener first: tf sent before the connection is lost, and a joint state
  // stamped before it would have no transform to look up (seen once under load: 'cart' missing for 5 s).
  for (const FrameInfo& f : d.frames)
  {
    ASSERT_TRUE(buffer.canTransform("world", f.name, ros::Time(0), ros::Duration(20.0))) << f.name;
    ASSERT_TRUE(buffer.canTransform("world", "reference/" + f.name, ros::Time(0), ros::Duration(20.0))) << f.name;
  }
  setPaused(rsp_ns, true);
  setPaused(node_ns, true);
  double worst_translation = 0.0, worst_rotation = 0.0;
  for (int k = 0; k < kStates; ++k)
  {
    // Inside every domain: angles anywhere, lengths near the starting state.
    Eigen::VectorXd q(model->coordinateCount()), qd = Eigen::VectorXd::Zero(model->coordinateCount());
    for (int j = 0; j < q.size(); ++j)
      q[j] = std::string(d.coordinates[j].unit) == "rad"
                 ? std::uniform_real_distribution<double>(-M_PI, M_PI)(rng)
                 : d.default_position[j] + std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
    setState(rsp_ns, q, qd);
    setState(node_ns, q, qd);
    const auto js_rsp = jointStateAt(rsp_ns, q), js_node = jointStateAt(node_ns, q);
    ASSERT_TRUE(js_rsp && js_node);
    const auto expected = rootTransforms(d.frames, parents, q);
    for (size_t i = 0; i < d.frames.size(); ++i)
    {
      const std::string frame = d.frames[i].name, reference = "reference/" + frame;
      const ros::Time t_rsp = d.frames[i].joint == FrameInfo::kFixed ? ros::Time(0) : js_rsp->header.stamp;
      const ros::Time t_node = d.frames[i].joint == FrameInfo::kFixed ? ros::Time(0) : js_node->header.stamp;
      ASSERT_TRUE(buffer.canTransform("world", frame, t_rsp, ros::Duration(5.0))) << frame;
      ASSERT_TRUE(buffer.canTransform("world", reference, t_node, ros::Duration(5.0))) << reference;
      const Eigen::Isometry3d a = toEigen(buffer.lookupTransform("world", frame, t_rsp).transform);
      const Eigen::Isometry3d b = toEigen(buffer.lookupTransform("world", reference, t_node).transform);
      const double dt = (a.translation() - b.translation()).norm(), dr = (a.linear() - b.linear()).norm();
      worst_translation = std::max(worst_translation, dt);
      worst_rotation = std::max(worst_rotation, dr);
      EXPECT_LE(dt, kTol) << system << ": " << frame << " at q = " << q.transpose();
      EXPECT_LE(dr, kTol) << system << ": " << frame << " at q = " << q.transpose();
      // Both equal the model's forward kinematics, so neither can be wrong in the same way as the other.
      EXPECT_LE((a.translation() - expected[i].translation()).norm(), kTol) << system << ": " << frame;
      EXPECT_LE((a.linear() - expected[i].linear()).norm(), kTol) << system << ": " << frame;

      std::string parent_rsp, parent_node;
      ASSERT_TRUE(buffer._getParent(frame, t_rsp, parent_rsp)) << frame;
      ASSERT_TRUE(buffer._getParent(reference, t_node, parent_node)) << reference;
      const std::string expected_parent = parents[i] < 0 ? "world" : d.frames[static_cast<size_t>(parents[i])].name;
      EXPECT_EQ(parent_rsp, expected_parent) << frame;
      EXPECT_EQ(parent_node, parents[i] < 0 ? "world" : "reference/" + expected_parent) << reference;
    }
  }
  const auto text = [](double v)
  {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  ::testing::Test::RecordProperty(system + "_worst_translation_m", text(worst_translation));
  ::testing::Test::RecordProperty(system + "_worst_rotation", text(worst_rotation));
  // With use_robot_state_publisher the node's own broadcaster is off: its frames come from robot_state_publisher only.
  for (const FrameInfo& f : d.frames)
    EXPECT_EQ(broadcasters.of(f.name), std::set<std::string>{rsp_ns + "/robot_state_publisher"}) << f.name;
  setPaused(rsp_ns, false);
  setPaused(node_ns, false);
}

TEST(RobotStatePublisher, GivesTheNodesFramesForEverySystem)
{
  Broadcasters broadcasters;
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
    compareSystem(system, buffer, broadcasters);
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "robot_state_publisher_test", 2);
}
