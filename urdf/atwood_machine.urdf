<?xml version="1.0"?>
<!-- atwood_machine, written by `rosrun lagrangian_sim robot_description atwood_machine`
     from its definition (include/lagrangian_sim/built_in_systems/atwood_machine.h). Do not edit.
     mass1 = 1.05 kg (m_1)
     mass2 = 1 kg (m_2)
     rope_length = 3 m (l)
     gravity = 9.81 m/s^2 (g)
     pulley_radius = 0.1 m (R)
     visual_density = 1000 kg/m^3
     Joints are named as the coordinates; feed robot_state_publisher the node's joint_states. Limits are
     the coordinates' domains, +-1e6 where there is none: the simulation does not use them. -->
<robot name="atwood_machine">
  <link name="world">
  </link>
  <link name="pulley">
    <visual name="pulley">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.020000000000000004"/></geometry>
      <material name="pulley"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
  </link>
  <joint name="pulley_joint" type="fixed">
    <parent link="world"/>
    <child link="pulley"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="mass1">
    <visual name="mass1">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.10163963568148535 0.10163963568148535 0.10163963568148535"/></geometry>
      <material name="mass1"><color rgba="0.2 0.4 0.9 1"/></material>
    </visual>
  </link>
  <joint name="z" type="prismatic">
    <parent link="pulley"/>
    <child link="mass1"/>
    <origin xyz="-0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3" effort="1e6" velocity="1e6"/>
  </joint>
  <link name="mass2">
    <visual name="mass2">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
      <material name="mass2"><color rgba="0.9 0.2 0.2 1"/></material>
    </visual>
  </link>
  <joint name="mass2_joint" type="prismatic">
    <parent link="pulley"/>
    <child link="mass2"/>
    <origin xyz="0.1 0 -3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3" effort="1e6" velocity="1e6"/>
    <mimic joint="z" multiplier="1" offset="0"/>
  </joint>
</robot>
