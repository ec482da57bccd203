<?xml version="1.0"?>
<!-- A test robot with <mimic> joints: a two-joint arm whose gripper's finger_b mirrors finger_a (multiplier -1,
     offset 0.02 m) and whose elbow_twin follows the elbow (0.5, 0.1 rad): 5 joints move on 3 coordinates. Turned
     joint origins and inertial frames, off-diagonal inertias, damping on every joint. -->
<robot name="gripper">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="0.02" iyy="0.03" izz="0.025" ixy="0.001" ixz="0" iyz="0.002"/></inertial>
    <visual><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/><dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0 0.02 0.2" rpy="0.1 0 0.2"/><mass value="2"/><inertia ixx="0.02" iyy="0.03" izz="0.025" ixy="0.001" ixz="0" iyz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.4" rpy="0 0.3 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/><dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="fore">
    <inertial><origin xyz="0.1 0 0"/><mass value="1.5"/><inertia ixx="0.02" iyy="0.03" izz="0.025" ixy="0.001" ixz="0" iyz="0.002"/></inertial>
    <visual><origin xyz="0.1 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.025" length="0.2"/></geometry></visual>
  </link>
  <joint name="elbow_twin" type="revolute">
    <parent link="upper"/><child link="twin"/>
    <origin xyz="0.05 0 0.3"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="5" velocity="1"/>
    <mimic joint="elbow" multiplier="0.5" offset="0.1"/><dynamics damping="0.3"/>
  </joint>
  <link name="twin">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.02" iyy="0.03" izz="0.025" ixy="0.001" ixz="0" iyz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.02 0.02 0.1"/></geometry></visual>
  </link>
  <joint name="finger_a" type="prismatic">
    <parent link="fore"/><child link="finger_a_link"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/><dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="finger_a_link">
    <inertial><origin xyz="0 0.01 0.02"/><mass value="0.2"/><inertia ixx="0.02" iyy="0.03" izz="0.025" ixy="0.001" ixz="0" iyz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.02"/><geometry><box size="0.02 0.01 0.04"/></geometry></visual>
  </link>
  <joint name="finger_b" type="prismatic">
    <parent link="fore"/><child link="finger_b_link"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="5" velocity="1"/>
    <mimic joint="finger_a" multiplier="-1" offset="0.02"/><dynamics damping="0.3"/>
  </joint>
  <link name="finger_b_link">
    <inertial><origin xyz="0 -0.01 0.02"/><mass value="0.2"/><inertia ixx="0.02" iyy="0.03" izz="0.025" ixy="0.001" ixz="0" iyz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.02"/><geometry><box size="0.02 0.01 0.04"/></geometry></visual>
  </link>
</robot>
