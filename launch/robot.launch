<?xml version="1.0"?>
<!-- A robot's URDF simulated exactly: robot_description loaded from urdf:=PATH, lagrangian_sim's node reading it
     (~robot_description), its joint_states named as the URDF's movable joints and its tf one frame per URDF link (as
     robot_state_publisher's), efforts in on `effort` (sensor_msgs/JointState, by joint name) or `generalized_force`.
     rviz:=true starts rviz with a RobotModel display of the URDF's own visuals and the node's markers. This is
     system.launch with urdf set; every other setting goes in config:=FILE.yaml (gravity, <joint>_damping,
     initial_position as a list or by joint name, any node setting).
       roslaunch lagrangian_sim robot.launch urdf:=$(rospack find lagrangian_sim)/urdf/seven_joint_arm.urdf rviz:=true -->
<launch>
  <arg name="urdf" default="$(find lagrangian_sim)/urdf/seven_joint_arm.urdf" doc="the robot's URDF: an absolute path (xacro files expanded first)"/>
  <arg name="ns" default="robot" doc="namespace of the node's topics and services"/>
  <arg name="config" default="" doc="a YAML file of private parameters (gravity, damping, initial state, settings); empty: none"/>
  <arg name="publish_rate" default="100.0" doc="output steps per simulated second, Hz (0.1 to 1e4)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s (1e-3 to 1e3); 0 = as fast as possible"/>
  <arg name="publish_clock" default="false" doc="publish /clock and stamp with simulation time (from 0)"/>
  <arg name="integrator" default="" doc="cvode_adams, cvode_bdf, rk4 or variational; empty: cvode_adams"/>
  <arg name="frame_id" default="world" doc="parent tf frame of the robot's root link"/>
  <arg name="interactive_markers" default="false" doc="a marker per particle and body to pull in rviz (on pull/update), with a menu: pause, resume, reset, hold here"/>
  <arg name="output" default="screen" doc="roslaunch output of the node: screen or log"/>
  <arg name="manager" default="" doc="a nodelet manager to run the simulator in (lagrangian_sim/Simulator); empty: a process of its own"/>
  <arg name="rviz" default="false" doc="start rviz with rviz_config"/>
  <arg name="rviz_config" default="$(find lagrangian_sim)/config/robot.rviz" doc="rviz display config"/>

  <include file="$(find lagrangian_sim)/launch/system.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="publish_rate" value="$(arg publish_rate)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="publish_clock" value="$(arg publish_clock)"/>
    <arg name="integrator" value="$(arg integrator)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="interactive_markers" value="$(arg interactive_markers)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="$(arg rviz_config)"/>
  </include>
</launch>
