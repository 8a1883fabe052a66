# KUKA KR 16-2 (16 kg, 1.61 m reach) hanging from the FIAB overhead rail: the KUKA of the FIAB.
name: kuka_kr16_2
description: KUKA KR 16-2 (16 kg, 1.61 m reach), ceiling mounted on the rail carriage.
urdf: urdf/kuka_kr16_2.urdf
base_link: base_link
tip_link: tool0
mounting:
  # Upside down under the cell's robot mount plate (the KR 16-2 is rated for ceiling mounting).
  position_mm: [0, 0, 0]
  rpy_deg: [180, 0, 0]
# Home: turned 45 deg towards the stations, the arm bent up under the rail, the wrist straight.
home_deg: [45, -70, -100, 0, -80, 0]
flange_to_tcp:
  # Midway between the closed fingertips: z is the approach, y the direction the fingers close.
  position_mm: [0, 0, 165]
  rpy_deg: [0, 0, 0]
gripper:
  description: >-
    Two-finger parallel gripper (Schunk PGN-plus 100 class) on a 20 mm adapter plate, with
    fingers closed on a pipe of up to 20 mm OD.
  # About 1.3 kg of gripper, 0.15 kg of adapter plate and 0.05 kg of fingers; its centre of
  # gravity on the flange axis, a little above the middle of the body.
  mass_kg: 1.5
  cog_mm: [0, 0, 55]
  pipe_od_mm: {min: 6, max: 20}
  collision:
    - {name: gripper_body, box: {size_mm: [80, 100, 90]}, pose: {position_mm: [0, 0, 45], rpy_deg: [0, 0, 0]}}
    - {name: finger_left, box: {size_mm: [20, 15, 90]}, pose: {position_mm: [0, 17.5, 135], rpy_deg: [0, 0, 0]}}
    - {name: finger_right, box: {size_mm: [20, 15, 90]}, pose: {position_mm: [0, -17.5, 135], rpy_deg: [0, 0, 0]}}
self_collision:
  disabled:
    - {links: [base_link, link_1], reason: "adjacent: the column turns on the base frame's A1 bearing"}
    - {links: [link_1, link_2], reason: "adjacent: the link arm hangs in the A2 housing"}
    - {links: [link_2, link_3], reason: "adjacent: the arm housing turns in the A3 housing"}
    - {links: [link_3, link_4], reason: "adjacent: the forearm turns about A4 inside the arm housing"}
    - {links: [link_4, link_5], reason: "adjacent: the in-line wrist's A5 fork"}
    - {links: [link_5, link_6], reason: "adjacent: the flange turns about A6 in the wrist"}
    - {links: [link_6, gripper], reason: "the gripper's adapter plate is bolted to the flange"}
    - {links: [link_5, gripper], reason: "A6 only turns the gripper about its own axis, 158 mm out from A5 and 88 mm clear of the wrist's housing"}
ik:
  model: opw
  opw: {a1_mm: 260, a2_mm: -35, b_mm: 0, c1_mm: 675, c2_mm: 680, c3_mm: 670, c4_mm: 158}
  joint_signs: [-1, 1, 1, -1, 1, -1]
  joint_offsets_deg: [0, -90, 0, 0, 0, 0]
controller:
  # KRL axis angles A1..A6 are the URDF joint values in degrees (ROS-Industrial convention).
  vendor: kuka
  joint_signs: [1, 1, 1, 1, 1, 1]
  joint_offsets_deg: [0, 0, 0, 0, 0, 0]
  gripper_output: 1
