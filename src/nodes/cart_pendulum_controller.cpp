// cart_pendulum_controller: the controller (ros/cart_pendulum_controller_node.h) in a process of its own.
#include "lagrangian_sim/ros/cart_pendulum_controller_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "cart_pendulum_controller");
  ros::NodeHandle nh, private_nh("~");
  try
  {
    lagrangian_sim::CartPendulumControllerNode node(nh, private_nh);
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("cart_pendulum_controller: %s", e.what());
    return 1;
  }
  return 0;
}
