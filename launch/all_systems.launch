<?xml version="1.0"?>
<!-- All three systems side by side, each in its own namespace with its own tf frames (prefixed by the system). -->
<launch>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s; 0 = as fast as possible"/>
  <arg name="log_period" default="1.0" doc="wall s between status lines; 0 = silent"/>
  <include file="$(find lagrangian_sim)/launch/cart_pendulum.launch">
    <arg name="tf_prefix" value="cart_pendulum"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="log_period" value="$(arg log_period)"/>
  </include>
  <include file="$(find lagrangian_sim)/launch/spring_pendulum.launch">
    <arg name="tf_prefix" value="spring_pendulum"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="log_period" value="$(arg log_period)"/>
  </include>
  <include file="$(find lagrangian_sim)/launch/atwood_machine.launch">
    <arg name="tf_prefix" value="atwood_machine"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="log_period" value="$(arg log_period)"/>
  </include>
</launch>
