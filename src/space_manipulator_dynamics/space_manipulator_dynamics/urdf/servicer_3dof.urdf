<?xml version="1.0"?>
<!--
  The 3-DOF arm of paper 003 (Blaise & Bazzocchi 2023) on its 1000 kg base.

  DH (Table 1): joint 1 d = 0.1273 m, alpha = pi/2; joint 2 a = 0.612 m; joint 3 a = 0.5723 m.
  Masses and centres of mass (Table 2), each in the frame of the joint that moves the link:
    link1 7.10 kg (0.021, 0, 0.027), link2 12.7 kg (0.380, 0, 0.158), link3 4.27 kg (0.240, 0, 0.068).
  Links are uniform cylinders of radius 0.04 m along the link (inertia about the centre of mass).
  Base (Table 4): uniform box 1 x 2 x 1 m (length x, width y, depth z), 1000 kg; the arm mount
  frame "mount" sits 0.1 m above the top face (section 5), i.e. 0.6 m above the base centre of mass.
  Initial joints (Table 4): (0, pi/2, 0) rad.
-->
<robot name="servicer_3dof">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1000"/>
      <inertia ixx="416.667" ixy="0" ixz="0" iyy="166.667" iyz="0" izz="416.667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.0 2.0 1.0"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.0 2.0 1.0"/></geometry>
    </collision>
  </link>
  <joint name="mount_fixed" type="fixed">
    <parent link="base_link"/>
    <child link="mount"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
  </joint>
  <link name="mount"/>
  <joint name="joint1" type="revolute">
    <parent link="mount"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="20" velocity="0.5"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.021 0 0.027" rpy="0 0 0"/>
      <mass value="7.1"/>
      <inertia ixx="0.0124281" ixy="0" ixz="0" iyy="0.0124281" iyz="0" izz="0.00568"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1273"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.06365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1273"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1273" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="20" velocity="0.5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.38 0 0.158" rpy="0 0 0"/>
      <mass value="12.7"/>
      <inertia ixx="0.01016" ixy="0" ixz="0" iyy="0.401472" iyz="0" izz="0.401472"/>
    </inertial>
    <visual>
      <origin xyz="0.306 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.612"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.306 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.612"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.612 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="20" velocity="0.5"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.24 0 0.068" rpy="0 0 0"/>
      <mass value="4.27"/>
      <inertia ixx="0.003416" ixy="0" ixz="0" iyy="0.118253" iyz="0" izz="0.118253"/>
    </inertial>
    <visual>
      <origin xyz="0.28615 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.5723"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.28615 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.5723"/></geometry>
    </collision>
  </link>
  <joint name="ee_fixed" type="fixed">
    <parent link="link3"/>
    <child link="ee"/>
    <origin xyz="0.5723 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee"/>
</robot>
