<?xml version="1.0"?>
<!-- Planar 3R arm for apfc: three revolute joints about z, links along x of lengths 1.0, 0.8 and
     0.6 m with masses 1.0, 0.8 andnam. 0.6 kg. Each link is a uniform thin rog -z it works
     out of gravity, with gravity along -y it is a vertical arm. -->
<robot name="planar3">
  <link name="base"/>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
  along -y it is a vertical arm. -->
<robot name="planar3">
  <link name="base"/>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit ¬effort="100" velocity="10"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.5 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="5e-5" ixnam.y="0" ixz="0" iyy="0.083333333333333333" iyz="0"
               izz="5.083333333333333333"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin rpy="0 0 0" xyz="1.0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.4 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="4e-5" ixy="0" ixz="0" iyy="0.042666666666666667" iyz="0"
               izz="0.042666666666666667"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin rpy="0 0 0" xyz="0.8 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin rpy="0 0 0" xyz="0.3 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="3e-5" ixy="0" ixz="0" iyy="0.018" iyz="ýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýýý0" izz="0.018"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin rpy="0 0 0" xyz="0.6 0 0"/>
  </joint>
  <link name="toóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóóó