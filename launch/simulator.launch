<?xml version="1.0"?>
<!-- The simulator of one system (system:=cart_pendulum, spring_pendulum or atwood_machine) in the namespace
     /$(arg ns), with config/<system>.yaml in its private namespace. rviz:=true starts rviz with config/<system>.rviz;
     use_robot_state_publisher:=true has robot_state_publisher broadcast the frames from the URDF (written from the
     same config) instead of the node. launch/<system>.launch is this file with the system chosen. -->
<launch>
  <arg name="system" default="cart_pendulum" doc="cart_pendulum, spring_pendulum or atwood_machine"/>
  <arg name="ns" default="$(arg system)" doc="namespace of the node's topics and services"/>
  <arg name="config" default="$(find lagrangian_sim)/config/$(arg system).yaml" doc="physical parameters and initial state"/>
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
  <arg name="use_robot_state_publisher" default="false"
       doc="true: robot_state_publisher broadcasts tf from the URDF and joint_states; the node's own tf is off"/>
  <arg name="rviz" default="false" doc="start rviz with rviz_config"/>
  <arg name="rviz_config" default="$(find lagrangian_sim)/config/$(arg system).rviz" doc="rviz display config"/>

  <group ns="$(arg ns)">
    <node pkg="$(eval 'nodelet' if manager else 'lagrangian_sim')" type="$(eval 'nodelet' if manager else system + '_node')" name="simulator"
          args="$(eval 'load lagrangian_sim/Simulator ' + manager if manager else '')" output="$(arg output)"
          required="true">
      <param if="$(eval manager != '')" name="system" type="str" value="$(arg system)"/>
      <rosparam command="load" file="$(arg config)"/>
      <param name="publish_rate" type="double" value="$(arg publish_rate)"/>
      <param name="real_time_factor" type="double" value="$(arg real_time_factor)"/>
      <param name="publish_clock" type="bool" value="$(arg publish_clock)"/>
      <param name="formulation" type="str" value="$(arg formulation)"/>
      <param name="integrator" type="str" value="$(arg integrator)"/>
      <param name="rel_tol" type="double" value="$(arg rel_tol)"/>
      <param name="abs_tol" type="double" value="$(arg abs_tol)"/>
      <param name="frame_id" type="str" value="$(arg frame_id)"/>
      <param name="tf_prefix" type="str" value="$(arg tf_prefix)"/>
      <param name="input_timeout" type="double" value="$(arg input_timeout)"/>
      <param name="lockstep_timeout" type="double" value="$(arg lockstep_timeout)"/>
      <param name="log_period" type="double" value="$(arg log_period)"/>
      <param name="marker_rate" type="double" value="$(arg marker_rate)"/>
      <param name="trail_length" type="double" value="$(arg trail_length)"/>
      <param name="interactive_markers" type="bool" value="$(arg interactive_markers)"/>
      <param name="publish_tf" type="bool" value="$(eval not use_robot_state_publisher)"/>
    </node>

    <!-- The URDF, written from this launch's config, frame_id and tf_prefix (for rviz's RobotModel display and
         robot_state_publisher). With use_robot_state_publisher, robot_state_publisher broadcasts the same frames. -->
    <param name="robot_description"
           command="rosrun lagrangian_sim robot_description $(arg system) --config '$(arg config)' --root '$(arg frame_id)' --prefix '$(arg tf_prefix)'"/>
    <node if="$(arg use_robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
          name="robot_state_publisher" output="$(arg output)">
      <param name="publish_frequency" type="double" value="$(arg publish_rate)"/>
    </node>

    <!-- In the system's namespace, so that the config's relative topic names (markers) resolve to this instance. -->
    <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
  </group>
</launch>
