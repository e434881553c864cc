<?xml version="1.0"?>
<!-- graspdb's own 7-DOF arm: the kinematics and joint limits KUKA publishes for the LBR iiwa 14 R820
     (link offsets 0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081 m; flange 0.045 m;
     limits +-170/120/170/120/170/120/175 deg, 85/85/100/75/130/135/135 deg/s), with primitive
     collision geometry (cylinders and spheres) drawn to enclose the links, and the same shapes as
     visual geometry (so a link whose collision element is removed is refused, not left unchecked). At q = 0 the arm
     stands straight up along +z of the base frame.
     Masses and inertias (for the simulated arm, issue 16): the values of the iiwa14 description in
     ../shared/data/robots/iiwa_description (Drake's, from KUKA's CAD), each link's principal moments with
     its axial one about z, its centre of mass at its collision shape's centre; efforts are KUKA's
     (320, 320, 176, 176, 110, 40, 40 N m). The gripper is not part of this file: the
     runtime mounts the artifact's gripper (models/grippers/*.json) on the "flange" link. -->
<robot name="graspdb_iiwa14">
  <link name="link_0">
    <inertial><origin xyz="0 0 0.075" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/></inertial>
    <visual><origin xyz="0 0 0.075" rpy="0 0 0"/><geometry><cylinder radius="0.12" length="0.15"/></geometry></visual>
    <collision><origin xyz="0 0 0.075" rpy="0 0 0"/><geometry><cylinder radius="0.12" length="0.15"/></geometry></collision>
  </link>
  <joint name="joint_1" type="revolute"><parent link="link_0"/><child link="link_1"/><origin xyz="0 0 0.1575" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967060" upper="2.967060" velocity="1.483530" effort="320"/></joint>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="5.76"/><inertia ixx="0.033" ixy="0" ixz="0" iyy="0.0333" iyz="0" izz="0.0123"/></inertial>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.2"/></geometry></collision>
  </link>
  <joint name="joint_2" type="revolute"><parent link="link_1"/><child link="link_2"/><origin xyz="0 0 0.2025" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.094395" upper="2.094395" velocity="1.483530" effort="320"/></joint>
  <link name="link_2">
    <inertial><origin xyz="0 0 0.06" rpy="0 0 0"/><mass value="6.35"/><inertia ixx="0.0305" ixy="0" ixz="0" iyy="0.0304" iyz="0" izz="0.011"/></inertial>
    <visual><origin xyz="0 0 0.0" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.0" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.085" length="0.16"/></geometry></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.085" length="0.16"/></geometry></collision>
  </link>
  <joint name="joint_3" type="revolute"><parent link="link_2"/><child link="link_3"/><origin xyz="0 0 0.2045" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967060" upper="2.967060" velocity="1.745329" effort="176"/></joint>
  <link name="link_3">
    <inertial><origin xyz="0 0 0.11" rpy="0 0 0"/><mass value="3.5"/><inertia ixx="0.025" ixy="0" ixz="0" iyy="0.0238" iyz="0" izz="0.0076"/></inertial>
    <visual><origin xyz="0 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.2"/></geometry></collision>
  </link>
  <joint name="joint_4" type="revolute"><parent link="link_3"/><child link="link_4"/><origin xyz="0 0 0.2155" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-2.094395" upper="2.094395" velocity="1.308997" effort="176"/></joint>
  <link name="link_4">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="3.5"/><inertia ixx="0.017" ixy="0" ixz="0" iyy="0.0164" iyz="0" izz="0.006"/></inertial>
    <visual><origin xyz="0 0 0.0" rpy="0 0 0"/><geometry><sphere radius="0.09"/></geometry></visual>
    <collision><origin xyz="0 0 0.0" rpy="0 0 0"/><geometry><sphere radius="0.09"/></geometry></collision>
    <visual><origin xyz="0 0 0.09" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.16"/></geometry></visual>
    <collision><origin xyz="0 0 0.09" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.16"/></geometry></collision>
  </link>
  <joint name="joint_5" type="revolute"><parent link="link_4"/><child link="link_5"/><origin xyz="0 0 0.1845" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.967060" upper="2.967060" velocity="2.268928" effort="110"/></joint>
  <link name="link_5">
    <inertial><origin xyz="0 0 0.065" rpy="0 0 0"/><mass value="3.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.0087" iyz="0" izz="0.00449"/></inertial>
    <visual><origin xyz="0 0 0.065" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.13"/></geometry></visual>
    <collision><origin xyz="0 0 0.065" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.13"/></geometry></collision>
  </link>
  <joint name="joint_6" type="revolute"><parent link="link_5"/><child link="link_6"/><origin xyz="0 0 0.2155" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.094395" upper="2.094395" velocity="2.356194" effort="40"/></joint>
  <link name="link_6">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.8"/><inertia ixx="0.0049" ixy="0" ixz="0" iyy="0.0047" iyz="0" izz="0.0036"/></inertial>
    <visual><origin xyz="0 0 0.0" rpy="0 0 0"/><geometry><sphere radius="0.08"/></geometry></visual>
    <collision><origin xyz="0 0 0.0" rpy="0 0 0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <joint name="joint_7" type="revolute"><parent link="link_6"/><child link="link_7"/><origin xyz="0 0 0.081" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.054326" upper="3.054326" velocity="2.356194" effort="40"/></joint>
  <link name="link_7">
    <inertial><origin xyz="0 0 0.02" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><origin xyz="0 0 0.0225" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.045"/></geometry></visual>
    <collision><origin xyz="0 0 0.0225" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.045"/></geometry></collision>
  </link>
  <joint name="flange_joint" type="fixed"><parent link="link_7"/><child link="flange"/><origin xyz="0 0 0.045" rpy="0 0 0"/></joint>
  <link name="flange"/>
</robot>
