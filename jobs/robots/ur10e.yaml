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
ik:
  model: ur
  ur: {d1_mm: 180.7, a2_mm: -612.7, a3_mm: -571.55, d4_mm: 174.15, d5_mm: 119.85, d6_mm: 116.55}
controller:
  # URScript joint positions are the URDF joint values in radians.
  vendor: ur
  gripper_output: 0
