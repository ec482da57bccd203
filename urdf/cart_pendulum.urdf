<?xml version="1.0"?>
<!-- cart_pendulum, written by `rosrun lagrangian_sim robot_description cart_pendulum`
     from its definition (include/lagrangian_sim/built_in_systems/cart_pendulum.h). Do not edit.
     cart_mass = 1 kg (m_Q)
     bob_mass = 0.1 kg (m_p)
     length = 0.5 m (l)
     gravity = 9.81 m/s^2 (g)
     visual_density = 1000 kg/m^3
     Joints are named as the coordinates; feed robot_state_publisher the node's joint_states. Limits are
     the coordinates' domains, +-1e6 where there is none: the simulation does not use them. -->
<robot name="cart_pendulum">
  <link name="world">
    <visual name="rail">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="40 0.01 0.01"/></geometry>
      <material name="rail"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
  </link>
  <link name="cart">
    <visual name="cart">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.15 0.125"/></geometry>
      <material name="cart"><color rgba="0.2 0.4 0.9 1"/></material>
    </visual>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/>
    <child link="cart"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-20" upper="20" effort="1e6" velocity="1e6"/>
  </joint>
  <link name="pole">
    <visual name="rod">
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.005" length="0.5"/></geometry>
      <material name="rod"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
  </link>
  <joint name="theta" type="continuous">
    <parent link="cart"/>
    <child link="pole"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="bob">
    <visual name="bob">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.028794119114848613"/></geometry>
      <material name="bob"><color rgba="0.9 0.2 0.2 1"/></material>
    </visual>
  </link>
  <joint name="bob_joint" type="fixed">
    <parent link="pole"/>
    <child link="bob"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>
</robot>
