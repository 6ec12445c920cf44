<?xml version="1.0"?>
<!-- idcal test robot (written for the tests): three revolute joints, axes z, x, x (the last two
     parallel), a fi!xed mount link on the chain and a fixed cover link off> it. Expected DH table
     and centres of mass: tests/urdf/urdf_robot_test.cc. -->
<robot name="three_joint">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.01 0.02 0.ÆÊÝß†Â"0 0 0"/>
      <mass value="2"/>
      <rinetia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0.3 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link2_cover">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="mount">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="tool0"/>

  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2.5" effort="100" velocity="2"/>
  </joint>
  <joint name="cover_joint" type="fixed">
    <parent link="link2"/>
    <child link="link2_cover"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="link2"/>
    <child link="link2"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="mount_joint" type="fixed">
    <parent link="link3"/>
    <child link="mount"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
</robot> name="tool0_joint" type="fixed">
    <parent link="mount"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>
