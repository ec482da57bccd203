<?xml version="1.0"?>
<!-- The atwood_machine simulator: launch/simulator.launch with system:=atwood_machine. Written by
     scripts/generate_launch from simulator.launch's arguments (edit those, then run it); see simulator.launch
     for what the node, robot_state_publisher and rviz do with them. -->
<launch>
  <arg name="ns" default="atwood_machine" doc="namespace of the node's topics and services"/>
  <arg name="config" default="$(find lagrangian_sim)/config/atwood_machine.yaml" doc="physical parameters and initial state"/>
  <arg name="publish_rate" default="100.0" doc="output steps per simulated second, Hz (0.1 to 1e4)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s (1e-3 to 1e3); 0 = as fast as possible"/>
  <arg name="publish_clock" default="false" doc="publish /clock and stamp with simulation time (from 0)"/>
  <arg name="formulation" default="minimal" doc="minimal, or constrained: Cartesian coordinates with Lagrange multipliers"/>
  <arg name="integrator" default="$(eval 'ida' if formulation == 'constrained' else 'cvode_adams')" doc="cvode_adams, cvode_bdf, rk4, ida or variational (ida or variational for formulation constrained)"/>
  <arg name="rel_tol" default="1e-12" doc="CVODE or IDA relative tolerance"/>
  <arg name="abs_tol" default="1e-12" doc="CVODE or IDA absolute tolerance, SI units of the state"/>
  <arg name="frame_id" default="world" doc="parent tf frame of the system"/>
  <arg name="tf_prefix" default="" doc="prefix of the system's tf frames (for several instances)"/>
  <arg name="input_timeout" default="0.0" doc="simulated s after which an input falls back to zero (up to 1e6); 0 = never"/>
  <arg name="lockstep_timeout" default="0.0" doc="wall s to wait after each sample for the input answering it (1e-3 to 60), while anything publishes inputs; 0 = no lockstep"/>
  <arg name="log_period" default="1.0" doc="wall s between status lines (up to 1e6); 0 = silent"/>
  <arg name="marker_rate" default="30.0" doc="wall Hz of the rviz markers (up to 1e3); 0 = none"/>
  <arg name="trail_length" default="0.0" doc="simulated s of path drawn behind the bodies (up to 600); 0 = none"/>
  <arg name="interactive_markers" default="false" doc="a marker per particle and body to pull in rviz (on pull/update), with a menu: pause, resume, reset, hold here"/>
  <arg name="output" default="screen" doc="roslaunch output of the node: screen or log"/>
  <arg name="manager" default="" doc="a nodelet manager to run the simulator in (lagrangian_sim/Simulator); empty: a process of its own"/>
  <arg name="use_robot_state_publisher" default="false" doc="true: robot_state_publisher broadcasts tf from the URDF and joint_states; the node's own tf is off"/>
  <arg name="rviz" default="false" doc="start rviz with rviz_config"/>
  <arg name="rviz_config" default="$(find lagrangian_sim)/config/atwood_machine.rviz" doc="rviz display config"/>
  <include file="$(find lagrangian_sim)/launch/simulator.launch" pass_all_args="true">
    <arg name="system" value="atwood_machine"/>
  </include>
</launch>
