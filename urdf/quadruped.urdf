<?xml version="1.0"?>
<!-- A small branched tree for lagrangian_sim: a quadruped's body fixed in the air (a fixed base: the root link
     does not move) with four legs of three joints each (hip roll about x, hip pitch about y, knee about y), primitive
     shapes so that rviz draws it without meshes, turned inertial frames with off-diagonal inertias, and a foot fixed
     at each leg's end. 12 movable joints. -->
<robot name="quadruped">
  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.07" iyy="0.26" izz="0.3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.6 0.3 0.12"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="front_left_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="front_left_hip"/>
    <origin xyz="0.25 0.12 0" rpy="0.05 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="front_left_hip">
    <inertial>
      <origin xyz="0 0.03 0" rpy="0 0 0.2"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" iyy="0.0012" izz="0.001" ixy="0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="front_left_hip_pitch" type="revolute">
    <parent link="front_left_hip"/>
    <child link="front_left_thigh"/>
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="front_left_thigh">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00425833" iyy="0.00425833" izz="0.00045" ixy="2e-05" ixz="0" iyz="3e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="front_left_knee" type="revolute">
    <parent link="front_left_thigh"/>
    <child link="front_left_shank"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.1" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="front_left_shank">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00124" iyy="0.00124" izz="6e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="front_left_foot_joint" type="fixed">
    <parent link="front_left_shank"/>
    <child link="front_left_foot"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
  </joint>
  <link name="front_left_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="2.4e-05" iyy="2.4e-05" izz="2.4e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="front_right_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="front_right_hip"/>
    <origin xyz="0.25 -0.12 0" rpy="-0.05 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="front_right_hip">
    <inertial>
      <origin xyz="0 -0.03 0" rpy="0 0 0.2"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" iyy="0.0012" izz="0.001" ixy="-0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="front_right_hip_pitch" type="revolute">
    <parent link="front_right_hip"/>
    <child link="front_right_thigh"/>
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="front_right_thigh">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="-0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00425833" iyy="0.00425833" izz="0.00045" ixy="2e-05" ixz="0" iyz="-3e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="front_right_knee" type="revolute">
    <parent link="front_right_thigh"/>
    <child link="front_right_shank"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.1" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="front_right_shank">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00124" iyy="0.00124" izz="6e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="front_right_foot_joint" type="fixed">
    <parent link="front_right_shank"/>
    <child link="front_right_foot"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
  </joint>
  <link name="front_right_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="2.4e-05" iyy="2.4e-05" izz="2.4e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="rear_left_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="rear_left_hip"/>
    <origin xyz="-0.25 0.12 0" rpy="0.05 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="rear_left_hip">
    <inertial>
      <origin xyz="0 0.03 0" rpy="0 0 0.2"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" iyy="0.0012" izz="0.001" ixy="0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="rear_left_hip_pitch" type="revolute">
    <parent link="rear_left_hip"/>
    <child link="rear_left_thigh"/>
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="rear_left_thigh">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00425833" iyy="0.00425833" izz="0.00045" ixy="2e-05" ixz="0" iyz="3e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="rear_left_knee" type="revolute">
    <parent link="rear_left_thigh"/>
    <child link="rear_left_shank"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.1" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="rear_left_shank">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00124" iyy="0.00124" izz="6e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="rear_left_foot_joint" type="fixed">
    <parent link="rear_left_shank"/>
    <child link="rear_left_foot"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
  </joint>
  <link name="rear_left_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="2.4e-05" iyy="2.4e-05" izz="2.4e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="rear_right_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="rear_right_hip"/>
    <origin xyz="-0.25 -0.12 0" rpy="-0.05 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="rear_right_hip">
    <inertial>
      <origin xyz="0 -0.03 0" rpy="0 0 0.2"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" iyy="0.0012" izz="0.001" ixy="-0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="rear_right_hip_pitch" type="revolute">
    <parent link="rear_right_hip"/>
    <child link="rear_right_thigh"/>
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="rear_right_thigh">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="-0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00425833" iyy="0.00425833" izz="0.00045" ixy="2e-05" ixz="0" iyz="-3e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="rear_right_knee" type="revolute">
    <parent link="rear_right_thigh"/>
    <child link="rear_right_shank"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.1" effort="40" velocity="8"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="rear_right_shank">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00124" iyy="0.00124" izz="6e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.22"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="rear_right_foot_joint" type="fixed">
    <parent link="rear_right_shank"/>
    <child link="rear_right_foot"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
  </joint>
  <link name="rear_right_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="2.4e-05" iyy="2.4e-05" izz="2.4e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
