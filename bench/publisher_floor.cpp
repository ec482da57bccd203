// The node benchmark's anchor (bench/node_bench.py): the least a roscpp node costs that publishes a robot's
// sensor_msgs/JointState at a fixed wall-clock rate, with nothing else to do. ROS's own share of the node's CPU at
// 1 kHz: serialising, handing each message to roscpp's transport thread and waking it, the socket writes, and the
// loop's sleeps. Usage: lagrangian_sim_publisher_floor [_joints:=7] [_rate:=1000] (publishes joint_states).
#include <string>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "publisher_floor");
  ros::NodeHandle nh, private_nh("~");
  const int joints = private_nh.param("joints", 7);
  const double rate = private_nh.param("rate", 1000.0);
  if (joints < 1 || !(rate > 0.0))
  {
    ROS_FATAL("parameters '%s' (>= 1) and '%s' (> 0) are out of range", private_nh.resolveName("joints").c_str(),
              private_nh.resolveName("rate").c_str());
    return 1;
  }
  ros::Publisher publisher = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  ros::AsyncSpinner spinner(1);  // as the simulator node's callbacks run beside its loop
  spinner.start();
  sensor_msgs::JointState message;
  for (int j = 0; j < joints; ++j)
    message.name.push_back("joint_" + std::to_string(j + 1));
  message.position.assign(joints, 0.0);
  message.velocity.assign(joints, 0.0);
  message.effort.assign(joints, 0.0);
  ros::WallRate period(rate);
  while (ros::ok())
  {
    message.header.stamp = ros::Time::now();
    for (double& q : message.position)
      q += 1e-3;
    publisher.publish(message);
    period.sleep();
  }
  return 0;
}
