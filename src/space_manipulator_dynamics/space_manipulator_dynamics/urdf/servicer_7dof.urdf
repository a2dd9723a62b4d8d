<?xml version="1.0"?>
<!--
  spacegnc servicer: a 6-DOF free-flying spacecraft carrying a 7-DOF arm (papers 000/001/002).

  The free-flyer joint of the base is added by Pinocchio (JointModelFreeFlyer), not declared here.
  Frames (REP 105 names): "base_link" is the spacecraft body frame at its centre of mass; the
  arm is mounted on the +x face and the end-effector frame "ee" has its x axis along the
  approach direction.

  Base: uniform box 1.6 x 1.6 x 1.6 m, 750 kg.
  Arm (55 kg): 3 shoulder joints (yaw z, pitch +y, roll x), elbow (pitch -y), 3 wrist joints
  (roll x, pitch -y, roll x), numbered 1-7 from base to tip. Links are uniform cylinders of
  radius 0.06 m laid along their x axis; lengths from joint i to joint i+1 (m) and masses (kg):
    link1 0.20 / 6, link2 0.20 / 6, link3 1.30 / 14, link4 1.30 / 14,
    link5 0.20 / 5, link6 0.15 / 4, link7 0.25 / 4 (to the ee frame).
  So upper arm (joint 2 to 4) = forearm (joint 4 to 6) = 1.5 m, wrist to ee = 0.4 m.
  At q_m0 = [0, 285, 0, 210, 0, 75, 0] deg the arm stands in an "M": upper arm 75 deg above the
  base x axis, forearm 75 deg below it, wrist level, ee at (2.276, 0, 0) m in the base frame,
  with its axes aligned with the base axes: the approach axis points at the target.
  Joint limits are +-2 pi (the papers' angles reach 285 deg); efforts 40 N m, rates 0.2 rad/s.
-->
<robot name="servicer_7dof">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="750"/>
      <inertia ixx="320" ixy="0" ixz="0" iyy="320" iyz="0" izz="320"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.6 1.6 1.6"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.6 1.6 1.6"/></geometry>
    </collision>
  </link>
  <!-- joint 1: shoulder yaw -->
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.9 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.0108" ixy="0" ixz="0" iyy="0.0254" iyz="0" izz="0.0254"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <!-- joint 2: shoulder pitch -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.0108" ixy="0" ixz="0" iyy="0.0254" iyz="0" izz="0.0254"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <!-- joint 3: shoulder roll -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.65 0 0" rpy="0 0 0"/>
      <mass value="14"/>
      <inertia ixx="0.0252" ixy="0" ixz="0" iyy="1.98427" iyz="0" izz="1.98427"/>
    </inertial>
    <visual>
      <origin xyz="0.65 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="1.3"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.65 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="1.3"/></geometry>
    </collision>
  </link>
  <!-- joint 4: elbow pitch -->
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="1.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.65 0 0" rpy="0 0 0"/>
      <mass value="14"/>
      <inertia ixx="0.0252" ixy="0" ixz="0" iyy="1.98427" iyz="0" izz="1.98427"/>
    </inertial>
    <visual>
      <origin xyz="0.65 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="1.3"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.65 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="1.3"/></geometry>
    </collision>
  </link>
  <!-- joint 5: wrist roll -->
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="1.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.009" ixy="0" ixz="0" iyy="0.0211667" iyz="0" izz="0.0211667"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <!-- joint 6: wrist pitch -->
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0072" ixy="0" ixz="0" iyy="0.0111" iyz="0" izz="0.0111"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.075 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>
  <!-- joint 7: wrist roll -->
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="40" velocity="0.2"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0072" ixy="0" ixz="0" iyy="0.0244333" iyz="0" izz="0.0244333"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="ee_fixed" type="fixed">
    <parent link="link7"/>
    <child link="ee"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee"/>
</robot>
