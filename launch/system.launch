<?xml version="1.0"?>
<!-- The simulator of the system described by a file (see the README's "Your own system"): lagrangian_node with
     ~system_file, in the namespace /$(arg ns), by default the system's name (the file's `name:`). The file's
     parameters are the defaults; config:=FILE.yaml loads overrides (and any node setting) into the node's private
     namespace. rviz:=true starts rviz with
     config/system.rviz (a sphere per particle, tf). The node broadcasts the particles' frames itself: they move as
     r_i(q, t), which no chain of one-coordinate joints reproduces. robot_description is set all the same, a link per
     particle on a floating joint (robot_state_publisher skips those), for rviz's RobotModel and other readers.
       roslaunch lagrangian_sim system.launch file:=$(rospack find lagrangian_sim)/system_files/double_pendulum.yaml
     With urdf:=ROBOT.urdf the system is the robot instead (robot.launch does so with the robot's rviz config). -->
<launch>
  <arg name="file" default="$(find lagrangian_sim)/system_files/double_pendulum.yaml" doc="the system file: a path or package:// URL"/>
  <arg name="urdf" default="" doc="a robot's URDF (an absolute path), the system instead of file: loaded into robot_description, which the node reads (~robot_description)"/>
  <!-- The default namespace is the system's name: the file's top-level `name:` (a path or a package:// URL), or the
       URDF's robot name. -->
  <arg name="ns" default="$(eval (lambda s: s[1:].split(s[0])[0])(open(urdf).read().split('&lt;robot', 1)[1].split('name=', 1)[1].lstrip()) if urdf else [l.split(':', 1)[1].split('#')[0].strip(' \'&quot;') for l in open(find(file.split('/')[2]) + '/' + '/'.join(file.split('/')[3:]) if file.startswith('package://') else file).read().splitlines() if l.startswith('name:')][0])" doc="namespace of the node's topics and services; default: the system's name (the file's name:, or the URDF's robot name)"/>
  <arg name="config" default="" doc="a YAML file of private parameters (the file's parameters, initial state, settings); empty: none"/>
  <arg name="publish_rate" default="100.0" doc="output steps per simulated second, Hz (0.1 to 1e4)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s (1e-3 to 1e3); 0 = as fast as possible"/>
  <arg name="publish_clock" default="false" doc="publish /clock and stamp with simulation time (from 0)"/>
  <arg name="integrator" default="" doc="cvode_adams, cvode_bdf, rk4, ida or variational; empty: ida for a file with constraints, otherwise cvode_adams"/>
  <arg name="rel_tol" default="1e-12" doc="CVODE relative tolerance"/>
  <arg name="abs_tol" default="1e-12" doc="CVODE absolute tolerance, SI units of the state"/>
  <arg name="frame_id" default="world" doc="parent tf frame of the system"/>
  <arg name="tf_prefix" default="" doc="prefix of the system's tf frames (for several instances)"/>
  <arg name="input_timeout" default="0.0" doc="simulated s after which an input falls back to zero (up to 1e6); 0 = never"/>
  <arg name="lockstep_timeout" default="0.0" doc="wall s to wait after each sample for the input answering it (1e-3 to 60), while anything publishes inputs; 0 = no lockstep"/>
  <arg name="log_period" default="1.0" doc="wall s between status lines (up to 1e6); 0 = silent"/>
  <arg name="marker_rate" default="100.0" doc="wall Hz of the rviz markers (up to 1e3); 0 = none. 100, not the built-in systems' 30: a rod between particles is redrawn only with the markers, and at 30 Hz its far end lags the frames"/>
  <arg name="trail_length" default="0.0" doc="simulated s of path drawn behind the bodies (up to 600); 0 = none"/>
  <arg name="interactive_markers" default="false" doc="a marker per particle and body to pull in rviz (on pull/update), with a menu: pause, resume, reset, hold here"/>
  <arg name="output" default="screen" doc="roslaunch output of the node: screen or log"/>
  <arg name="manager" default="" doc="a nodelet manager to run the simulator in (lagrangian_sim/Simulator); empty: a process of its own"/>
  <arg name="rviz" default="false" doc="start rviz with rviz_config"/>
  <arg name="rviz_config" default="$(find lagrangian_sim)/config/system.rviz" doc="rviz display config"/>

  <group ns="$(arg ns)">
    <node pkg="$(eval 'nodelet' if manager else 'lagrangian_sim')" type="$(eval 'nodelet' if manager else 'lagrangian_node')" name="simulator"
          args="$(eval 'load lagrangian_sim/Simulator ' + manager if manager else '')" output="$(arg output)"
          required="true">
      <param unless="$(eval urdf != '')" name="system_file" type="str" value="$(arg file)"/>
      <param if="$(eval urdf != '')" name="robot_description" type="str" value="robot_description"/>
      <rosparam if="$(eval config != '')" command="load" file="$(arg config)"/>
      <param name="publish_rate" type="double" value="$(arg publish_rate)"/>
      <param name="real_time_factor" type="double" value="$(arg real_time_factor)"/>
      <param name="publish_clock" type="bool" value="$(arg publish_clock)"/>
      <param if="$(eval integrator != '')" name="integrator" type="str" value="$(arg integrator)"/>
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
    </node>
    <param unless="$(eval urdf != '')" name="robot_description"
           command="rosrun lagrangian_sim robot_description '$(arg file)' --config '$(arg config)' --root '$(arg frame_id)' --prefix '$(arg tf_prefix)'"/>
    <!-- A robot's own URDF, as robot_state_publisher and rviz's RobotModel read it: the node's tf frames are its links. -->
    <param if="$(eval urdf != '')" name="robot_description" textfile="$(arg urdf)"/>
    <!-- In the system's namespace, so that the config's relative topic names (markers) resolve to this instance. -->
    <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
  </group>
</launch>
