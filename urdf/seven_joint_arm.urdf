<?xml version="1.0"?>
<!-- A 7-joint arm for lagrangian_sim's URDF front end (roslaunch, rviz, the tests and the benchmarks), drawn with
     primitive shapes, no meshes: joint frames turned by rpy as on a real arm (each joint's z axis along its turn),
     off-diagonal inertias where a link's mass is off its axes, a camera fixed to link_4 and a gripper fixed to
     link_7 (their masses merge into the links they are fixed to). The inertial values are illustrative, not a real
     arm's; every one is a body's (its principal moments obey the triangle inequality). -->
<robot name="seven_joint_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.02" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.1"/></geometry>
      <material name="base_color"><color rgba="0.3 0.3 0.3 1"/></material>
    </visual>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0 -0.02 -0.08" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.025" iyy="0.024" izz="0.009" ixy="0.0" ixz="0.0" iyz="0.0012"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.24"/></geometry>
      <material name="link_1_color"><color rgba="0.9 0.9 0.9 1"/></material>
    </visual>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0 -0.07 0.03" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.024" iyy="0.009" izz="0.025" ixy="0.0" ixz="0.0" iyz="-0.0015"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.06 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
      <material name="link_2_color"><color rgba="0.9 0.9 0.9 1"/></material>
    </visual>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.03 0.02 -0.07" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.018" iyy="0.017" izz="0.007" ixy="-0.0008" ixz="0.0011" iyz="0.0009"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
      <material name="link_3_color"><color rgba="0.2 0.5 0.9 1"/></material>
    </visual>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="-0.03 0.05 0.02" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.017" iyy="0.007" izz="0.018" ixy="0.0013" ixz="0.0" iyz="0.0"/>
    </inertial>
    <visual>
      <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2"/></geometry>
      <material name="link_4_color"><color rgba="0.9 0.9 0.9 1"/></material>
    </visual>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0 0.03 -0.1" rpy="0.1 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.015" iyy="0.014" izz="0.004" ixy="0.0" ixz="0.0" iyz="-0.0012"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.26"/></geometry>
      <material name="link_5_color"><color rgba="0.2 0.5 0.9 1"/></material>
    </visual>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="0.04 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.003" iyy="0.004" izz="0.004" ixy="0.0" ixz="0.0004" iyz="0.0"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.12"/></geometry>
      <material name="link_6_color"><color rgba="0.9 0.9 0.9 1"/></material>
    </visual>
  </link>
  <link name="link_7">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" iyy="0.0008" izz="0.0006" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="link_7_color"><color rgba="0.3 0.3 0.3 1"/></material>
    </visual>
  </link>
  <link name="camera">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004" iyy="0.0003" izz="0.0004" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.04 0.1 0.04"/></geometry>
      <material name="camera_color"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
  </link>
  <link name="gripper">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0009" iyy="0.0005" izz="0.0009" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.16 0.06"/></geometry>
      <material name="gripper_color"><color rgba="0.6 0.6 0.6 1"/></material>
    </visual>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="87" velocity="2.2"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.76" upper="1.76" effort="87" velocity="2.2"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="87" velocity="2.2"/>
    <dynamics damping="0.4" friction="0.0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.07" upper="-0.07" effort="87" velocity="2.2"/>
    <dynamics damping="0.4" friction="0.0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="2.6"/>
    <dynamics damping="0.2" friction="0.0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.02" upper="3.75" effort="12" velocity="2.6"/>
    <dynamics damping="0.2" friction="0.0"/>
  </joint>
  <joint name="joint_7" type="continuous">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12" velocity="2.6"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="link_4"/>
    <child link="camera"/>
    <origin xyz="0 0.12 0.07" rpy="0 0 0.3"/>
  </joint>
  <joint name="gripper_mount" type="fixed">
    <parent link="link_7"/>
    <child link="gripper"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.785398163397448"/>
  </joint>
</robot>
