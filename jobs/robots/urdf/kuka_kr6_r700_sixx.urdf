<?xml version="1.0"?>
<!--
  KUKA KR 6 R700 sixx (KR AGILUS), in the ROS-Industrial layout (kuka_kr6_support): link frames
  aligned with base_link at q = 0, where the arm is stretched forward horizontally; axes 1, 4
  and 6 point along -z, -x, -x so that joint values equal the controller's A1..A6. The chain is
  exactly the OPW model of jobs/robots/kuka_kr6_r700_sixx.yaml (a1 25, a2 -35, b 0, c1 400,
  c2 315, c3 365, c4 80 mm; joint 2 offset -90 deg; signs -1 1 1 -1 1 -1).
  Limits and speeds: KUKA data sheet KR 6 R700 sixx: A1 +-170 deg, A2 +45/-190, A3 +156/-120,
  A4 +-185, A5 +-120, A6 +-350 deg; 360, 300, 360, 381, 388, 615 deg/s.
  Collision geometry: primitives sized from the data sheet's dimension drawings and kept to
  each link's own casting, so that neighbours meet only at their joint: base 208 x 208 mm
  footprint (260 x 240 mm with the connector box), link arm 120 x 110 mm ending in the A3
  housing (110 mm across, a cylinder about A3 rather than a box reaching past it), forearm tube
  90 mm across from the arm housing to the wrist fork, wrist 90 mm, flange 64 mm.
-->
<robot name="kuka_kr6_r700_sixx">
  <link name="base_link">
    <collision>
      <origin xyz="-0.02 0 0.10" rpy="0 0 0"/>
      <geometry><box size="0.26 0.24 0.20"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision name="column">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.24"/></geometry>
    </collision>
    <collision name="shoulder">
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.22 0.15"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision name="rocker">
      <origin xyz="0.115 0 0" rpy="0 0 0"/>
      <geometry><box size="0.31 0.12 0.11"/></geometry>
    </collision>
    <collision name="elbow">
      <origin xyz="0.315 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <collision>
      <origin xyz="-0.01 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.17 0.13 0.15"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <collision>
      <origin xyz="0.18 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <collision>
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.032" length="0.02"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0.400" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.3161255787892263" upper="0.7853981633974483" effort="0" velocity="5.235987755982989"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0.315 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.722713633111154" effort="0" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="0" velocity="6.649704450098396"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0.365 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="0" velocity="6.771877497737998"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0.080 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="0" velocity="10.733774899765127"/>
  </joint>
  <joint name="joint_a6-tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
