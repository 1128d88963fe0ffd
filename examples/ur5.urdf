<?xml version="1.0"?>
<!-- UR5 from Universal Robots' published DH parameters (standard DH: d1 0.089159, a2 -0.425,
     a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823, alpha 90/0/0/90/-90/0 deg). Joint i turns about z
     at the end of row i-1; collision: one cylinder per link along its DH segment (radii
     approximate, 3.5-6 cm), and the base. Written for clamp; kinematics exact to the table. -->
<robot name="ur5">
  <link name="base_link"><collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.075" length="0.06"/></geometry></collision></link>
  <link name="link1"><collision><origin xyz="0 0 0.0445795" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.089159"/></geometry></collision></link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" velocity="3.15" effort="150"/></joint>
  <link name="link2"><collision><origin xyz="-0.2125 0 0" rpy="0 1.5707963267948966 3.1415926535897931"/><geometry><cylinder radius="0.055" length="0.425"/></geometry></collision></link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.0 0 0.089159" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" velocity="3.15" effort="150"/></joint>
  <link name="link3"><collision><origin xyz="-0.196125 0 0" rpy="0 1.5707963267948966 3.1415926535897931"/><geometry><cylinder radius="0.045" length="0.39225"/></geometry></collision></link>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="-0.425 0 0.0" rpy="0.0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.1416" upper="3.1416" velocity="3.15" effort="150"/></joint>
  <link name="link4"><collision><origin xyz="0 0 0.054575" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.10915"/></geometry></collision></link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="-0.39225 0 0.0" rpy="0.0 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" velocity="3.2" effort="150"/></joint>
  <link name="link5"><collision><origin xyz="0 0 0.047325" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.09465"/></geometry></collision></link>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="0.0 0 0.10915" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" velocity="3.2" effort="150"/></joint>
  <link name="link6"><collision><origin xyz="0 0 0.04115" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.0823"/></geometry></collision></link>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.0 0 0.09465" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-6.2832" upper="6.2832" velocity="3.2" effort="150"/></joint>
  <link name="tool0"/>
  <joint name="flange" type="fixed"><parent link="link6"/><child link="tool0"/><origin xyz="0.0 0 0.0823" rpy="0.0 0 0"/></joint>
</robot>
