<?xml version="1.0"?>
<!--
  Kinova JACO2, 7 DOF, spherical wrist, 3 fingers (model j2s7s300): kinematics only.

  Written for clamp from the joint origins, axes and limits of Kinova's published
  description j2s7s300 (lengths in m, angles in rad). No meshes, inertias or finger joints:
  the hand is rigid (its collision spheres live in clamp-jaco2's body model).
  Joints 1, 3, 5, 7 are continuous; 2, 4, 6 revolute with position limits.
  With every joint at pi the arm stands straight up.
-->
<robot name="j2s7s300">
  <link name="root"/>
  <link name="j2s7s300_link_base"/>
  <link name="j2s7s300_link_1"/>
  <link name="j2s7s300_link_2"/>
  <link name="j2s7s300_link_3"/>
  <link name="j2s7s300_link_4"/>
  <link name="j2s7s300_link_5"/>
  <link name="j2s7s300_link_6"/>
  <link name="j2s7s300_link_7"/>
  <link name="j2s7s300_end_effector"/>

  <joint name="connect_root_and_world" type="fixed">
    <parent link="root"/>
    <child link="j2s7s300_link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <joint name="j2s7s300_joint_1" type="continuous">
    <parent link="j2s7s300_link_base"/>
    <child link="j2s7s300_link_1"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.14159265358979 0"/>
    <limit effort="40" velocity="0.628319"/>
  </joint>

  <joint name="j2s7s300_joint_2" type="revolute">
    <parent link="j2s7s300_link_1"/>
    <child link="j2s7s300_link_2"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.5707963267949 0 3.14159265358979"/>
    <limit effort="80" lower="0.820304748437335" upper="5.46288055874225" velocity="0.628319"/>
  </joint>

  <joint name="j2s7s300_joint_3" type="continuous">
    <parent link="j2s7s300_link_2"/>
    <child link="j2s7s300_link_3"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 -0.205 0" rpy="-1.5707963267949 0 0"/>
    <limit effort="40" velocity="0.628319"/>
  </joint>

  <joint name="j2s7s300_joint_4" type="revolute">
    <parent link="j2s7s300_link_3"/>
    <child link="j2s7s300_link_4"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0 -0.205" rpy="1.5707963267949 0 3.14159265358979"/>
    <limit effort="40" lower="0.523598775598299" upper="5.75958653158129" velocity="0.628319"/>
  </joint>

  <joint name="j2s7s300_joint_5" type="continuous">
    <parent link="j2s7s300_link_4"/>
    <child link="j2s7s300_link_5"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.5707963267949 0 3.14159265358979"/>
    <limit effort="20" velocity="0.837758"/>
  </joint>

  <joint name="j2s7s300_joint_6" type="revolute">
    <parent link="j2s7s300_link_5"/>
    <child link="j2s7s300_link_6"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0 -0.10375" rpy="1.5707963267949 0 3.14159265358979"/>
    <limit effort="20" lower="1.13446401379631" upper="5.14872129338327" velocity="0.837758"/>
  </joint>

  <joint name="j2s7s300_joint_7" type="continuous">
    <parent link="j2s7s300_link_6"/>
    <child link="j2s7s300_link_7"/>
    <axis xyz="0 0 1"/>
    <origin xyz="0 0.10375 0" rpy="-1.5707963267949 0 3.14159265358979"/>
    <limit effort="20" velocity="0.837758"/>
  </joint>

  <joint name="j2s7s300_joint_end_effector" type="fixed">
    <parent link="j2s7s300_link_7"/>
    <child link="j2s7s300_end_effector"/>
    <axis xyz="0 0 0"/>
    <origin xyz="0 0 -0.1600" rpy="3.14159265358979 0 1.5707963267949"/>
  </joint>
</robot>
