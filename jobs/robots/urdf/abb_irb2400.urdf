<?xml version="1.0"?>
<!--
  ABB IRB 2400-10, in the ROS-Industrial layout (abb_irb2400_support): every link frame is
  aligned with base_link at the zero configuration, joint origins are the zero-configuration
  geometry, and tool0 is the flange with z out of it. At q = 0 the upper arm points up and the
  forearm forward. The chain is exactly the OPW model of jobs/robots/abb_irb2400_10.yaml
  (a1 100, a2 -135, b 0, c1 615, c2 705, c3 755, c4 85 mm; joint 3 offset -90 deg).
  Limits and speeds: ABB product specification IRB 2400 (3HAC042195-001): axis 1 +-180 deg,
  axis 2 +110/-100, axis 3 +65/-60, axis 4 +-200, axis 5 +-120, axis 6 +-400 deg;
  150, 150, 150, 360, 360, 450 deg/s.
  Collision geometry: primitives sized from the specification's dimension drawings (footprint
  723 x 600 mm, turret diameter about 500 mm, forearm tube about 140 mm), slightly generous.
-->
<robot name="abb_irb2400_10">
  <link name="base_link">
    <collision name="plinth">
      <origin xyz="-0.06 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.723 0.600 0.220"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision name="turret">
      <origin xyz="0 0 0.36" rpy="0 0 0"/>
      <geometry><cylinder radius="0.25" length="0.28"/></geometry>
    </collision>
    <collision name="shoulder">
      <origin xyz="0.08 0 0.615" rpy="0 0 0"/>
      <geometry><box size="0.34 0.46 0.26"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision>
      <origin xyz="0 0 0.3525" rpy="0 0 0"/>
      <geometry><box size="0.16 0.20 0.86"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <collision>
      <origin xyz="-0.03 0 0.10" rpy="0 0 0"/>
      <geometry><box size="0.42 0.26 0.27"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <collision>
      <origin xyz="0.37 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.50"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.065" length="0.16"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <collision>
      <origin xyz="-0.015 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.100 0 0.615" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7453292519943295" upper="1.9198621771937625" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0 0.705" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.1344640137963142" effort="0" velocity="2.6179938779914944"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.135" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.490658503988659" upper="3.490658503988659" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0.755 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0.085 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="0" velocity="7.853981633974483"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
