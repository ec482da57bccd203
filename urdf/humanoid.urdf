<?xml version="1.0"?>
<!-- A 30-joint tree for lagrangian_sim's benchmarks: a humanoid whose pelvis is fixed (the root link does not
     move), a three-joint waist, a neck, two seven-joint arms and two six-joint legs; primitive shapes. -->
<robot name="humanoid">
  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.3 0.15"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="waist_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso_yaw"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="150" velocity="4"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="torso_yaw">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="waist_pitch" type="revolute">
    <parent link="torso_yaw"/>
    <child link="torso_pitch"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="150" velocity="4"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="torso_pitch">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="waist_roll" type="revolute">
    <parent link="torso_pitch"/>
    <child link="torso_roll"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="150" velocity="4"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="torso_roll">
    <inertial>
      <origin xyz="0 0 0.22" rpy="0 0.05 0"/>
      <mass value="12"/>
      <inertia ixx="0.25" iyy="0.2" izz="0.12" ixy="0.002" ixz="0.001" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.22" rpy="0 0 0"/>
      <geometry><box size="0.22 0.36 0.42"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="neck_yaw" type="revolute">
    <parent link="torso_roll"/>
    <child link="head"/>
    <origin xyz="0 0 0.46" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="4"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.02 0 0.1" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.015" iyy="0.015" izz="0.012" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso_roll"/>
    <child link="left_shoulder_pitch_link"/>
    <origin xyz="0 0.21 0.38" rpy="0.2 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder_pitch_link"/>
    <child link="left_shoulder_roll_link"/>
    <origin xyz="0 0.02 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="left_shoulder_roll_link"/>
    <child link="left_shoulder_yaw_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0.05 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00817" iyy="0.00817" izz="0.00098" ixy="0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_shoulder_yaw_link"/>
    <child link="left_elbow_link"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_elbow_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_wrist_yaw" type="revolute">
    <parent link="left_elbow_link"/>
    <child link="left_wrist_yaw_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_wrist_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0.05 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.00327563" iyy="0.00327563" izz="0.00055125" ixy="0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.2"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="left_wrist_pitch" type="revolute">
    <parent link="left_wrist_yaw_link"/>
    <child link="left_wrist_pitch_link"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_wrist_roll" type="revolute">
    <parent link="left_wrist_pitch_link"/>
    <child link="left_wrist_roll_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="left_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="0 0.1 -0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="left_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_hip_pitch_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="left_hip_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0.03 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0558333" iyy="0.0558333" izz="0.005" ixy="0.0002" ixz="0.0001" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_hip_pitch_link"/>
    <child link="left_knee_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="left_knee_link">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0.03 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0348958" iyy="0.0348958" izz="0.003125" ixy="0.0002" ixz="0.0001" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_knee_link"/>
    <child link="left_ankle_pitch_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="left_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_pitch_link"/>
    <child link="left_ankle_roll_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="left_ankle_roll_link">
    <inertial>
      <origin xyz="0.03 0 -0.04" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.002" iyy="0.005" izz="0.006" ixy="0" ixz="0.0003" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.22 0.1 0.05"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso_roll"/>
    <child link="right_shoulder_pitch_link"/>
    <origin xyz="0 -0.21 0.38" rpy="-0.2 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder_pitch_link"/>
    <child link="right_shoulder_roll_link"/>
    <origin xyz="0 -0.02 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="right_shoulder_roll_link"/>
    <child link="right_shoulder_yaw_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="-0.05 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00817" iyy="0.00817" izz="0.00098" ixy="0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="right_elbow" type="revolute">
    <parent link="right_shoulder_yaw_link"/>
    <child link="right_elbow_link"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_elbow_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_wrist_yaw" type="revolute">
    <parent link="right_elbow_link"/>
    <child link="right_wrist_yaw_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_wrist_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="-0.05 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.00327563" iyy="0.00327563" izz="0.00055125" ixy="0.0001" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.2"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="right_wrist_pitch" type="revolute">
    <parent link="right_wrist_yaw_link"/>
    <child link="right_wrist_pitch_link"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_wrist_roll" type="revolute">
    <parent link="right_wrist_pitch_link"/>
    <child link="right_wrist_roll_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="right_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="0 -0.1 -0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="right_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_hip_pitch_link"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="right_hip_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="-0.03 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0558333" iyy="0.0558333" izz="0.005" ixy="0.0002" ixz="0.0001" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_hip_pitch_link"/>
    <child link="right_knee_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="right_knee_link">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="-0.03 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0348958" iyy="0.0348958" izz="0.003125" ixy="0.0002" ixz="0.0001" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_knee_link"/>
    <child link="right_ankle_pitch_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="right_ankle_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_pitch_link"/>
    <child link="right_ankle_roll_link"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="120" velocity="6"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="right_ankle_roll_link">
    <inertial>
      <origin xyz="0.03 0 -0.04" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.002" iyy="0.005" izz="0.006" ixy="0" ixz="0.0003" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.22 0.1 0.05"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
