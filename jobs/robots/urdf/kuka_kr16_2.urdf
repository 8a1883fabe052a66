<?xml version="1.0"?>
<!--
  KUKA KR 16-2 (KR 16 R1610-2), in the ROS-Industrial layout (kuka_kr16_support): link frames
  aligned with base_link at q = 0, where the arm is stretched forward horizontally; axes 1, 4
  and 6 point along -z, -x, -x so that joint values equal the controller's A1..A6. The chain is
  exactly the OPW model of jobs/robots/kuka_kr16_2.yaml (a1 260, a2 -35, b 0, c1 675, c2 680,
  c3 670, c4 158 mm; joint 2 offset -90 deg; signs -1 1 1 -1 1 -1).
  Limits and speeds: KUKA specification KR 6-2, KR 16-2 (data sheet of the KR 16-2, 16 kg,
  1611 mm reach, floor or ceiling mounting): A1 +-185 deg, A2 +35/-155, A3 +154/-130, A4 +-350,
  A5 +-130, A6 +-350 deg; 156, 156, 156, 330, 330, 615 deg/s.
  Collision geometry: primitives from the specification's dimension drawings, rounded up to
  the next 10 mm and kept to each link's own casting so that neighbours meet only at their
  joint: base frame 480 x 440 mm, 240 mm high; rotating column about 440 mm across up to the
  A2 housing (400 mm wide); link arm 200 x 220 mm between A2 and A3 with the A3 housing about
  240 mm across; arm housing behind A3 about 300 x 260 mm; forearm tube 150 mm diameter up to
  the in-line wrist (140 mm); flange 100 mm (ISO 9409-1-A50 pattern on a 31.5 mm pitch circle).
-->
<robot name="kuka_kr16_2">
  <link name="base_link">
    <collision name="base_frame">
      <origin xyz="-0.04 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.48 0.44 0.24"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision name="column">
      <origin xyz="0 0 -0.28" rpy="0 0 0"/>
      <geometry><cylinder radius="0.22" length="0.29"/></geometry>
    </collision>
    <collision name="a2_housing">
      <origin xyz="0.18 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.36 0.40 0.28"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision name="link_arm">
      <origin xyz="0.33 0 0" rpy="0 0 0"/>
      <geometry><box size="0.50 0.20 0.22"/></geometry>
    </collision>
    <collision name="a3_housing">
      <origin xyz="0.68 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.12" length="0.24"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <collision name="arm_housing">
      <origin xyz="-0.05 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.30 0.26 0.26"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <collision name="forearm">
      <origin xyz="0.38 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.40"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <collision name="wrist">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.07" length="0.20"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <collision name="flange">
      <origin xyz="-0.02 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0.675" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="0" velocity="2.722713633111154"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.260 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.705260340591211" upper="0.6108652381980153" effort="0" velocity="2.722713633111154"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0.680 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2689280275926285" upper="2.6878070480712677" effort="0" velocity="2.722713633111154"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="0" velocity="5.759586531581287"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0.670 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2689280275926285" upper="2.2689280275926285" effort="0" velocity="5.759586531581287"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0.158 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="0" velocity="10.733774899765127"/>
  </joint>
  <joint name="joint_a6-tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
