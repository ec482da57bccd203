// Two cart pendulums side by side in namespaces /first and /second, with tf prefixes: each has its own topics,
// services and frames, and each follows its own state.
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
TEST(TwoInstances, EachHasItsOwnStateTopicsAndFrames)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  setPaused("/first", true);
  setPaused("/second", true);
  const auto a = freshJointState("/first");
  const auto b = freshJointState("/second");
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->position, b->position) << "the instances started from different states";
  for (const auto& [ns, js] : {std::make_pair(std::string("first"), a), std::make_pair(std::string("second"), b)})
  {
    const auto model = modelOfNode("cart_pendulum", "/" + ns + "/simulator");
    const auto r = model->particlePositions(vec(js->position));
    ASSERT_TRUE(buffer.canTransform("world", ns + "/bob", ros::Time(0), ros::Duration(5.0))) << ns;
    const auto cart = buffer.lookupTransform("world", ns + "/cart", ros::Time(0)).transform.translation;
    const auto bob = buffer.lookupTransform("world", ns + "/bob", ros::Time(0)).transform.translation;
    EXPECT_NEAR(cart.x, r[0].x, 1e-9) << ns;
    EXPECT_NEAR(bob.x, r[1].x, 1e-9) << ns;
    EXPECT_NEAR(bob.z, r[1].y, 1e-9) << ns;
  }
  // Resetting one leaves the other alone.
  call<std_srvs::Empty>("/first/reset");
  EXPECT_EQ(freshJointState("/second")->position, b->position);
  setPaused("/first", false);
  setPaused("/second", false);
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "two_instances_test", 1);
}
