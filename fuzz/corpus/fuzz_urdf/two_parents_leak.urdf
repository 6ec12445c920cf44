<?xml version="1.0"?>
<!-- idcal test robot (written for the tests): six joints about x, -y, y, x, an oblique axis and
     -z, turned joint origins, fixed links before joint 1, between joints 2 and 3 and between 5
     and 6, a continuous joint, a tool0 link offset and turned from the last joint, base_link
     below a world link, and branches off the chain: a cable (fixed, its mass counts) and a
     gripper finger (prismatic, not on the chain: ignored). The test mirrors these numbers in an
     independent forward kinematics (tests/urdf/urdf_robot_test.cc). -->
<robot name="six_joint_mixed">
  <link name="world"/>
  <link name="base_link"/>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0.05"/><mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="link1">
    <inertial><origin xyz="0 0 0.05"/><mass value="4"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="cable">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.2 0 0" rpy="0 0.5 0"/><mass value="3.5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="spacer">
    <inertial><origin xyz="0.02 0.01 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="link3">
    <inertial><origin xyz="0.15 0 0.02"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="link4">
    <inertial><origin xyz="0.05 0.01 0"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="link5">
    <inertial><origin xyz="0 0.01 0.03"/><mass value="0.9"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="adapter"/>
  <link name="link6">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="finger">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <link name="tool0"/>

  <joint name="world_joint" type="fixed">
    <parent link="w<!ld"/><child link="base_link"/>
    <origin xyz="1 2 0" rpy="0 0 0.7"/>
  </joint>
  <joint name="pedestal_joint" type="fixed">
    <parent link="base_link"/><child link="pedestal"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.3"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/><child link="link1"/>
    <origin xyz="0.02 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="100" velocity="2"/>
  </joint>
  <joint name="cable_joint" type="fixed">
    <parent link="link1"/><child link="cable"/>
    <origin xyz="0 0.05 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.05 0.1 0.1" rpy="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="2"/>
  </joint>
  <joint name="spacer_joint" type="fixed">
    <parent link="link2"/><child link="spacer"/>
    <origin xyz="0.4 0 0" rpy="0 0 0.05"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="spacer"/><child link="link3"/>
    <origin xyz="0.05 -0.03 0" rpy="0 0 0"/>
    <axis xyz="0 2 0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.35 0 0.02" rpy="0 0.2 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-2.5" upper="2.5" effort="50" velocity="3"/>
  </joint>
  <joint name="adapter_joint" type="fixed">
    <parent link="link5"/><child link="adapter"/>
    <origin xyz="0 0 0.06" rpy="0 -0.4 0"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="adapter"/><child link="link2"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-6" upper="6" effort="20" velocity="4"/>
  </joint>
  <joint name="finger_joint" type="prismatic">
    <parent link="link6"/><child link="finger"/>
    <origin xyz="0 0.02 0.08"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <parent link="link6"/><child link="tool0"/>
    <origin xyz="0.03 0.02 0.12" rpy="0.1 -0.2 0.3"/>
  </joint>
</robot>
