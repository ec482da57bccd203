<?xml version="1.0"?>
<!-- All three systems side by side, each in its own namespace with its own tf frames (prefixed by the system) under
     its own root frame <system>/origin, placed in world by urdf/all_systems_layout.urdf. rviz:=true shows them all
     with config/all_systems.rviz. -->
<launch>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s (1e-3 to 1e3); 0 = as fast as possible"/>
  <arg name="log_period" default="1.0" doc="wall s between status lines (up to 1e6); 0 = silent"/>
  <arg name="marker_rate" default="30.0" doc="wall Hz of the rviz markers (up to 1e3); 0 = none"/>
  <arg name="trail_length" default="0.0" doc="simulated s of path drawn behind the bodies (up to 600); 0 = none"/>
  <arg name="interactive_markers" default="false" doc="a marker per particle and body to pull in rviz (on each system's pull/update)"/>
  <arg name="use_robot_state_publisher" default="false"
       doc="true: robot_state_publisher broadcasts each system's tf from its URDF; the nodes' own tf is off"/>
  <arg name="rviz" default="false" doc="start rviz with config/all_systems.rviz"/>

  <group ns="all_systems_layout">
    <param name="robot_description" textfile="$(find lagrangian_sim)/urdf/all_systems_layout.urdf"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  </group>
  <include file="$(find lagrangian_sim)/launch/simulator.launch">
    <arg name="system" value="cart_pendulum"/>
    <arg name="tf_prefix" value="cart_pendulum"/>
    <arg name="frame_id" value="cart_pendulum/origin"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="log_period" value="$(arg log_period)"/>
    <arg name="marker_rate" value="$(arg marker_rate)"/>
    <arg name="trail_length" value="$(arg trail_length)"/>
    <arg name="interactive_markers" value="$(arg interactive_markers)"/>
    <arg name="use_robot_state_publisher" value="$(arg use_robot_state_publisher)"/>
  </include>
  <include file="$(find lagrangian_sim)/launch/simulator.launch">
    <arg name="system" value="spring_pendulum"/>
    <arg name="tf_prefix" value="spring_pendulum"/>
    <arg name="frame_id" value="spring_pendulum/origin"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="log_period" value="$(arg log_period)"/>
    <arg name="marker_rate" value="$(arg marker_rate)"/>
    <arg name="trail_length" value="$(arg trail_length)"/>
    <arg name="interactive_markers" value="$(arg interactive_markers)"/>
    <arg name="use_robot_state_publisher" value="$(arg use_robot_state_publisher)"/>
  </include>
  <include file="$(find lagrangian_sim)/launch/simulator.launch">
    <arg name="system" value="atwood_machine"/>
    <arg name="tf_prefix" value="atwood_machine"/>
    <arg name="frame_id" value="atwood_machine/origin"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="log_period" value="$(arg log_period)"/>
    <arg name="marker_rate" value="$(arg marker_rate)"/>
    <arg name="trail_length" value="$(arg trail_length)"/>
    <arg name="interactive_markers" value="$(arg interactive_markers)"/>
    <arg name="use_robot_state_publisher" value="$(arg use_robot_state_publisher)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find lagrangian_sim)/config/all_systems.rviz"/>
</launch>
