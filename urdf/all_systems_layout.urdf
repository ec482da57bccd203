<?xml version="1.0"?>
<!-- Where all_systems.launch places the three systems side by side: each system's root frame <system>/origin, fixed
     in world (m), published by a robot_state_publisher on tf_static. The spring pendulum's pivot and the pulley sit
     1.5 m up, left and right of the cart's rail, so that nothing overlaps at the default parameters. -->
<robot name="all_systems_layout">
  <link name="world"/>
  <link name="cart_pendulum/origin"/>
  <link name="spring_pendulum/origin"/>
  <link name="atwood_machine/origin"/>
  <joint name="cart_pendulum_origin" type="fixed">
    <parent link="world"/>
    <child link="cart_pendulum/origin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="spring_pendulum_origin" type="fixed">
    <parent link="world"/>
    <child link="spring_pendulum/origin"/>
    <origin xyz="-2.5 0 1.5" rpy="0 0 0"/>
  </joint>
  <joint name="atwood_machine_origin" type="fixed">
    <parent link="world"/>
    <child link="atwood_machine/origin"/>
    <origin xyz="2.5 0 1.5" rpy="0 0 0"/>
  </joint>
</robot>
