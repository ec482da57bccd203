<?xml version="1.0"?>
<!-- spring_pendulum, written by `rosrun lagrangian_sim robot_description spring_pendulum`
     from its definition (include/lagrangian_sim/built_in_systems/spring_pendulum.h). Do not edit.
     mass = 1 kg (m)
     stiffness = 20 N/m (k)
     rest_length = 0 m (r_0)
     gravity = 9.81 m/s^2 (g)
     spring_model = potential
     visual_density = 1000 kg/m^3
     Joints are named as the coordinates; feed robot_state_publisher the node's joint_states. Limits are
     the coordinates' domains, +-1e6 where there is none: the simulation does not use them. -->
<robot name="spring_pendulum">
  <link name="world">
    <visual name="pivot">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018610514726982"/></geometry>
      <material name="pivot"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
  </link>
  <link name="spring">
  </link>
  <joint name="theta" type="continuous">
    <parent link="world"/>
    <child link="spring"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="bead">
    <visual name="bead">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06203504908994"/></geometry>
      <material name="bead"><color rgba="0.2 0.7 0.3 1"/></material>
    </visual>
  </link>
  <joint name="r" type="prismatic">
    <parent link="spring"/>
    <child link="bead"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1e+06" effort="1e6" velocity="1e6"/>
  </joint>
</robot>
