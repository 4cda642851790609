<?xml version="1.0"?>
<!--
  The turntable of Perez-Vidal et al. (2009), Section 6.2: a disk on a revolute joint
  about the world Z axis, its top surface in the plane z = 0 (parallel to the robot's
  X-Y plane), with a coloured circular marker whose centre is 0.177 m from the axle.
  The joint has no friction here: the drive (vs_drake/cartesian_robot.py) is a speed
  servo tau = b_t (omega - phidot), given to the plant as joint damping b_t plus a constant
  torque b_t omega, omega = 2 pi / 2.5 rad/s (the axis is vertical: gravity exerts no torque).
-->
<robot name="turntable">
  <material name="black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="grey"><color rgba="0.45 0.45 0.45 1"/></material>
  <material name="marker_red"><color rgba="0.9 0.1 0.1 1"/></material>

  <!-- The stand is fixed: Drake's world link, visuals only. -->
  <link name="world">
    <visual><origin xyz="0 0 -0.33"/><geometry><cylinder radius="0.06" length="0.6"/></geometry><material name="grey"/></visual>
  </link>

  <link name="disk">
    <visual><origin xyz="0 0 -0.01"/><geometry><cylinder radius="0.25" length="0.02"/></geometry><material name="black"/></visual>
    <!-- The marker: a painted disk 0.06 m across centred on frame "marker", 0.5 mm proud
         of the surface so that it renders on top. -->
    <visual name="marker_paint"><origin xyz="0.177 0 0.00025"/><geometry><cylinder radius="0.03" length="0.0005"/></geometry><material name="marker_red"/></visual>
    <inertial><origin xyz="0 0 -0.01"/><mass value="3"/>
      <inertia ixx="0.047" iyy="0.047" izz="0.094" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="turntable_joint" type="continuous">
    <parent link="world"/><child link="disk"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
  </joint>

  <frame name="marker" link="disk" xyz="0.177 0 0" rpy="0 0 0"/>
</robot>
