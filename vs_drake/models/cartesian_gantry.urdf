<?xml version="1.0"?>
<!--
  3-DOF Cartesian (gantry) robot after Perez-Vidal et al. (2009), Section 6.1, Fig. 9b:
  1.7 m high, 2.3 m long (X), 1.4 m wide (Y). World frame: origin on the turntable's
  top surface at its axle, Z up; the floor is at z = -0.6 m (the turntable stands on a
  0.6 m table), so the frame's top rails are at z = 1.1 m.

  Joints (prismatic, positions in m): at q = 0 the camera's optical centre is 1.0 m
  above the turntable axle, so q_x and q_y are the camera's world x and y.
    x_joint  bridge along X   travel +-1.0 m   moving mass 60 kg (bridge 30 + Y 18 + Z 10 + tool 2)
    y_joint  carriage along Y travel +-0.6 m   moving mass 30 kg (carriage 18 + Z 10 + tool 2)
    z_joint  ram along Z      travel +-0.3 m   moving mass 12 kg (ram and tool plate)
  Viscous friction of guides and drive (URDF damping; Drake models no Coulomb joint
  friction): X 40, Y 25, Z 30 N s/m.

  Actuators: Siemens 1FK6 servos through rack-and-pinion drives with an effective
  radius r = 0.02 m (pinion radius / gearbox ratio), F = T / r:
    X, Y: 16 Nm stall -> 800 N peak (effort limit), 10.5 Nm nominal -> 525 N continuous
    Z:    11 Nm stall -> 550 N peak (effort limit),  6 Nm nominal   -> 300 N continuous
  The low-level controllers clamp to the peak force (vs_drake/cartesian_robot.py).

  Frames (on the ram, no bodies of their own): end_effector at the ram's lower end;
  camera_optical follows Drake's camera convention, +Z along the optical axis (pointing down, normal to the turntable),
  +X along world X, +Y along world -Y (image rows grow towards world -y).
-->
<robot name="cartesian_gantry">
  <material name="steel"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.18 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>

  <!-- The fixed frame is Drake's world link: it carries the visuals of the posts and rails
       and no mass (welded bodies would cost every dynamics evaluation for nothing). -->
  <link name="world">
    <!-- Four posts from the floor (z = -0.6) to z = 1.0 and two 0.1 m rails on top: the
         frame is 1.7 m high overall, 2.3 m long and 1.4 m wide. -->
    <visual><origin xyz="1.1 0.65 0.2"/><geometry><box size="0.1 0.1 1.6"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="1.1 -0.65 0.2"/><geometry><box size="0.1 0.1 1.6"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-1.1 0.65 0.2"/><geometry><box size="0.1 0.1 1.6"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-1.1 -0.65 0.2"/><geometry><box size="0.1 0.1 1.6"/></geometry><material name="steel"/></visual>
    <!-- Two X rails along the top; the bridge rides on them at z = 1.1. -->
    <visual><origin xyz="0 0.65 1.05"/><geometry><box size="2.3 0.1 0.1"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 -0.65 1.05"/><geometry><box size="2.3 0.1 0.1"/></geometry><material name="steel"/></visual>
  </link>

  <link name="x_bridge">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.12 1.4 0.1"/></geometry><material name="dark"/></visual>
    <inertial><origin xyz="0 0 0.05"/><mass value="30"/>
      <inertia ixx="4.92" iyy="0.06" izz="4.94" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="x_joint" type="prismatic">
    <parent link="world"/><child link="x_bridge"/>
    <origin xyz="0 0 1.1"/><axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" effort="800" velocity="2.0"/>
    <dynamics damping="40"/>
  </joint>

  <link name="y_carriage">
    <visual><origin xyz="0 0 0"/><geometry><box size="0.2 0.2 0.12"/></geometry><material name="dark"/></visual>
    <inertial><mass value="18"/><inertia ixx="0.08" iyy="0.08" izz="0.12" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="y_joint" type="prismatic">
    <parent link="x_bridge"/><child link="y_carriage"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" effort="800" velocity="2.0"/>
    <dynamics damping="25"/>
  </joint>

  <link name="z_ram">
    <visual><origin xyz="0 0 0.2"/><geometry><box size="0.08 0.08 0.6"/></geometry><material name="steel"/></visual>
    <!-- Tool plate with the camera at the ram's lower end (z = -0.1 in this link). -->
    <visual><origin xyz="0 0 -0.07"/><geometry><box size="0.1 0.07 0.06"/></geometry><material name="orange"/></visual>
    <inertial><origin xyz="0 0 0.15"/><mass value="12"/>
      <inertia ixx="0.40" iyy="0.40" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="z_joint" type="prismatic">
    <parent link="y_carriage"/><child link="z_ram"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="550" velocity="1.0"/>
    <dynamics damping="30"/>
  </joint>

  <!-- The tool plate and camera ride on the ram: frames, not bodies, so the dynamics
       carry no massless links (the ram's 12 kg includes them). -->
  <frame name="end_effector" link="z_ram" xyz="0 0 -0.1" rpy="0 0 0"/>
  <frame name="camera_optical" link="z_ram" xyz="0 0 -0.1" rpy="3.141592653589793 0 0"/>

  <transmission name="x_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="x_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="x_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="y_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="y_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="y_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="z_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="z_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="z_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
