# ABB IRB 2400-10 hanging from the FIAB overhead rail: the default robot.
name: abb_irb2400_10
description: ABB IRB 2400-10 (10 kg, 1.55 m reach), inverted on the rail carriage.
urdf: urdf/abb_irb2400.urdf
base_link: base_link
tip_link: tool0
mounting:
  # Upside down under the cell's robot mount plate.
  position_mm: [0, 0, 0]
  rpy_deg: [180, 0, 0]
# Home: the arm folded up under the rail, the gripper pointing down, clear of the fixture table.
home_deg: [0, -80, 0, 0, 80, 0]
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
    - {links: [base_link, link_1], reason: "adjacent: the turret turns on the plinth's axis 1 bearing"}
    - {links: [link_1, link_2], reason: "adjacent: the lower arm hangs in the shoulder's axis 2 bearing"}
    - {links: [link_2, link_3], reason: "adjacent: the upper arm housing turns on the elbow's axis 3 bearing"}
    - {links: [link_3, link_4], reason: "adjacent: the forearm tube turns about axis 4 inside the upper arm housing"}
    - {links: [link_4, link_5], reason: "adjacent: the wrist's axis 5 fork"}
    - {links: [link_5, link_6], reason: "adjacent: the flange turns about axis 6 in the wrist"}
    - {links: [link_4, link_6], reason: "axis 5's +-120 deg keeps the flange, 85 mm out from axis 5, at least 50 mm from the forearm tube's end"}
    - {links: [link_6, gripper], reason: "the gripper's adapter plate is bolted to the flange"}
    - {links: [link_5, gripper], reason: "axis 6 only turns the gripper about its own axis, 85 mm out from axis 5 and 20 mm clear of the wrist's housing"}
ik:
  model: opw
  opw: {a1_mm: 100, a2_mm: -135, b_mm: 0, c1_mm: 615, c2_mm: 705, c3_mm: 755, c4_mm: 85}
  joint_signs: [1, 1, 1, 1, 1, 1]
  joint_offsets_deg: [0, 0, -90, 0, 0, 0]
controller:
  # RAPID jointtarget angles are the URDF joint values in degrees.
  vendor: abb
  joint_signs: [1, 1, 1, 1, 1, 1]
  joint_offsets_deg: [0, 0, 0, 0, 0, 0]
  gripper_output: 1
  gripper_signal: doGripper1
