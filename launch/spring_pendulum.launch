<?xml version="1.0"?>
<!-- The spring_pendulum simulator in the namespace /$(arg ns), with config/spring_pendulum.yaml in its private namespace. -->
<launch>
  <arg name="ns" default="spring_pendulum" doc="namespace of the node's topics and services"/>
  <arg name="config" default="$(find lagrangian_sim)/config/spring_pendulum.yaml" doc="physical parameters and initial state"/>
  <arg name="publish_rate" default="100.0" doc="output steps per simulated second, Hz"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s; 0 = as fast as possible"/>
  <arg name="publish_clock" default="false" doc="publish /clock and stamp with simulation time (from 0)"/>
  <arg name="integrator" default="cvode_adams" doc="cvode_adams, cvode_bdf or rk4"/>
  <arg name="rel_tol" default="1e-12" doc="CVODE relative tolerance"/>
  <arg name="abs_tol" default="1e-12" doc="CVODE absolute tolerance, SI units of the state"/>
  <arg name="frame_id" default="world" doc="parent tf frame of the system"/>
  <arg name="tf_prefix" default="" doc="prefix of the system's tf frames (for several instances)"/>
  <arg name="input_timeout" default="0.0" doc="simulated s after which an input falls back to zero; 0 = never"/>
  <arg name="log_period" default="1.0" doc="wall s between status lines; 0 = silent"/>
  <arg name="marker_rate" default="30.0" doc="wall Hz of the rviz markers; 0 = none"/>
  <arg name="trail_length" default="0.0" doc="simulated s of path drawn behind the bodies; 0 = none"/>
  <arg name="output" default="screen" doc="roslaunch output of the node: screen or log"/>

  <group ns="$(arg ns)">
    <node pkg="lagrangian_sim" type="spring_pendulum_node" name="simulator" output="$(arg output)" required="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="publish_rate" type="double" value="$(arg publish_rate)"/>
      <param name="real_time_factor" type="double" value="$(arg real_time_factor)"/>
      <param name="publish_clock" type="bool" value="$(arg publish_clock)"/>
      <param name="integrator" type="str" value="$(arg integrator)"/>
      <param name="rel_tol" type="double" value="$(arg rel_tol)"/>
      <param name="abs_tol" type="double" value="$(arg abs_tol)"/>
      <param name="frame_id" type="str" value="$(arg frame_id)"/>
      <param name="tf_prefix" type="str" value="$(arg tf_prefix)"/>
      <param name="input_timeout" type="double" value="$(arg input_timeout)"/>
      <param name="log_period" type="double" value="$(arg log_period)"/>
      <param name="marker_rate" type="double" value="$(arg marker_rate)"/>
      <param name="trail_length" type="double" value="$(arg trail_length)"/>
    </node>
  </group>
</launch>
