<?xml version="1.0"?>
<!--
  Universal Robots UR10e in the layout of ur_description (e-series): each joint origin is the
  previous DH link's Tx(a) Rx(alpha) followed by Tz(d), every axis is the local z, so joint
  values equal the controller's and the chain is exactly the DH model of jobs/robots/ur10e.yaml
  (d1 180.7, a2 -612.7, a3 -571.55, d4 174.15, d5 119.85, d6 116.55 mm; alpha = 90, 0, 0, 90,
  -90, 0 deg). base_link is the controller's base frame (ur_description's "base"); tool0 is the
  flange, z out of it.
  Limits and speeds: UR10e technical specification: working range +-360 deg on every joint,
  speed 120 deg/s (base, shoulder) and 180 deg/s (elbow, wrists); the elbow is limited to
  +-180 deg as in ur_description, because beyond that the arm folds through itself.
  Collision geometry: primitives sized from the UR10e dimension drawing (base diameter 190 mm,
  upper arm tube about 120 mm, forearm tube about 90 mm, wrists about 90 mm).
-->
<robot name="ur10e">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.095" length="0.09"/></geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <collision name="column">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.10"/></geometry>
    </collision>
    <collision name="joint">
      <origin xyz="0 0.03 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.075" length="0.20"/></geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <collision name="tube">
      <origin xyz="-0.30635 0 0.176" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.50"/></geometry>
    </collision>
    <collision name="elbow">
      <origin xyz="-0.6127 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.17"/></geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <collision>
      <origin xyz="-0.2858 0 0.06" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.46"/></geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <collision>
      <origin xyz="0 -0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.13"/></geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <collision>
      <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.13"/></geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <collision>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.025"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.1807" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.0943951023931953"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.0943951023931953"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.6127 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.57155 0 0.17415" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 -0.11985 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0.11655 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3-tool0" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
