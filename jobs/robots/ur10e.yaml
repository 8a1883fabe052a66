# Universal Robots UR10e hanging from the FIAB overhead rail.
name: ur10e
description: Universal Robots UR10e (12.5 kg, 1.3 m reach), ceiling mounted on the rail carriage.
urdf: urdf/ur10e.urdf
base_link: base_link
tip_link: tool0
mounting:
  position_mm: [0, 0, 0]
  rpy_deg: [180, 0, 0]
# Home: the arm folded up under the rail, clear of the fixture table.
home_deg: [0, -90, 90, -90, -90, 0]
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
    - {links: [base_link, shoulder_link], reason: "adjacent: the shoulder turns on the base's joint"}
    - {links: [shoulder_link, upper_arm_link], reason: "adjacent: joined by the shoulder lift joint"}
    - {links: [upper_arm_link, forearm_link], reason: "adjacent: joined by the elbow joint"}
    - {links: [forearm_link, wrist_1_link], reason: "adjacent: joined by wrist 1"}
    - {links: [wrist_1_link, wrist_2_link], reason: "adjacent: joined by wrist 2"}
    - {links: [wrist_2_link, wrist_3_link], reason: "adjacent: joined by wrist 3"}
    - {links: [wrist_1_link, wrist_3_link], reason: "wrist 2 turns wrist 3 about an axis 120 mm out from wrist 1's housing; the e-series wrists turn through full circles without meeting"}
    - {links: [wrist_3_link, gripper], reason: "the gripper's adapter plate is bolted to the tool flange"}
    - {links: [wrist_2_link, gripper], reason: "wrist 3 only turns the gripper about its own axis, 117 mm out from wrist 2's axis"}
ik:
  model: ur
  ur: {d1_mm: 180.7, a2_mm: -612.7, a3_mm: -571.55, d4_mm: 174.15, d5_mm: 119.85, d6_mm: 116.55}
controller:
  # URScript joint positions are the URDF joint values in radians.
  vendor: ur
  gripper_output: 0
