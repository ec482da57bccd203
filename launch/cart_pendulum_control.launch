<?xml version="1.0"?>
<!-- The cart_pendulum simulator with cart_pendulum_controller in its namespace (included by
     cart_pendulum_balance.launch and cart_pendulum_swing_up.launch). The controller follows the simulator's clock
     through /use_sim_time when publish_clock is true. -->
<launch>
  <arg name="mode" default="balance" doc="balance or swing_up"/>
  <arg name="initial_theta" default="0.2" doc="the rod's initial angle from upright, rad"/>
  <arg name="ns" default="cart_pendulum" doc="namespace of the simulator's and the controller's topics and services"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s (1e-3 to 1e3); 0 = as fast as possible"/>
  <arg name="publish_clock" default="false" doc="publish /clock, stamp with simulation time, and run the controller on it"/>
  <arg name="q_weights" default="[10.0, 100.0, 1.0, 1.0]" doc="LQR weights on x, theta, x_dot, theta_dot"/>
  <arg name="r_weight" default="0.1" doc="LQR weight on the force, 1/N^2"/>
  <arg name="max_force" default="5.0" doc="the force is saturated at this, N"/>
  <arg name="capture_angle" default="0.35" doc="LQR takes over within |theta| below this, rad"/>
  <arg name="capture_rate" default="3.0" doc="... and |theta'| below this, rad/s"/>
  <arg name="lockstep_timeout" default="0.1" doc="the simulator waits after each sample up to this long (wall s) for the controller's force, so that it acts from the very next step at any real_time_factor (0 included); 0 = no lockstep"/>
  <arg name="log_period" default="1.0" doc="wall s between the simulator's status lines; 0 = silent"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen or log"/>
  <arg name="rviz" default="false" doc="start rviz"/>
  <arg name="nodelet" default="false" doc="true: the simulator and the controller as nodelets in one manager ($(arg ns)/manager), which passes their messages without serialising them"/>

  <param name="/use_sim_time" type="bool" value="$(arg publish_clock)"/>
  <include file="$(find lagrangian_sim)/launch/cart_pendulum.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="publish_clock" value="$(arg publish_clock)"/>
    <arg name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <arg name="log_period" value="$(arg log_period)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="manager" value="$(eval 'manager' if nodelet else '')"/>
  </include>
  <rosparam param="/$(arg ns)/simulator/initial_position" subst_value="true">[0.0, $(arg initial_theta)]</rosparam>
  <rosparam param="/$(arg ns)/simulator/initial_velocity">[0.0, 0.0]</rosparam>
  <group ns="$(arg ns)">
    <node if="$(arg nodelet)" pkg="nodelet" type="nodelet" name="manager" args="manager" output="$(arg output)"
          required="true"/>
    <node pkg="$(eval 'nodelet' if nodelet else 'lagrangian_sim')"
          type="$(eval 'nodelet' if nodelet else 'cart_pendulum_controller')" name="controller"
          args="$(eval 'load lagrangian_sim/CartPendulumController manager' if nodelet else '')" output="$(arg output)"
          required="true">
      <param name="mode" type="str" value="$(arg mode)"/>
      <rosparam param="q_weights" subst_value="true">$(arg q_weights)</rosparam>
      <param name="r_weight" type="double" value="$(arg r_weight)"/>
      <param name="max_force" type="double" value="$(arg max_force)"/>
      <param name="capture_angle" type="double" value="$(arg capture_angle)"/>
      <param name="capture_rate" type="double" value="$(arg capture_rate)"/>
      <!-- The simulator starts before the controller is ready: start it over once the controller is. -->
      <param name="reset_on_start" type="bool" value="true"/>
    </node>
  </group>
</launch>
