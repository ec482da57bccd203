<?xml version="1.0"?>
<!-- The cart pendulum under control: the simulator starting 0.2 rad from upright, the controller in balance mode (LQR only).
     roslaunch lagrangian_sim cart_pendulum_balance.launch [rviz:=true] [publish_clock:=true real_time_factor:=0] -->
<launch>
  <arg name="ns" default="cart_pendulum" doc="namespace of the simulator's and the controller's topics and services"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s (1e-3 to 1e3); 0 = as fast as possible"/>
  <arg name="publish_clock" default="false" doc="publish /clock, stamp with simulation time, and run the controller on it"/>
  <arg name="max_force" default="5.0" doc="the force is saturated at this, N"/>
  <arg name="lockstep_timeout" default="0.1" doc="wall s the simulator waits after each sample for the controller's force (any real_time_factor, 0 included); 0 = no lockstep"/>
  <arg name="nodelet" default="false" doc="true: the simulator and the controller as nodelets in one manager"/>
  <arg name="log_period" default="1.0" doc="wall s between the simulator's status lines; 0 = silent"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen or log"/>
  <arg name="rviz" default="false" doc="start rviz"/>
  <include file="$(find lagrangian_sim)/launch/cart_pendulum_control.launch" pass_all_args="true">
    <arg name="mode" value="balance"/>
    <arg name="initial_theta" value="0.2"/>
  </include>
</launch>
