# Test robot for the export tests: ur10e.yaml with a non-trivial controller convention.
# Universal Robots UR10e hanging from the FIAB overhead rail.
name: ur10e_conv
description: Universal Robots UR10e (12.5 kg, 1.3 m reach), ceiling mounted on the rail carriage.
urdf: ../../../jobs/robots/urdf/ur10e.urdf
base_link: base_link
tip_link: tool0
mounting:
  position_mm: [0, 0, 0]
  rpy_deg: [180, 0, 0]
flange_to_tcp:
  # Midway between the closed fingertips: z is the approach, y the direction the fingers close.
  # Turned, to exercise the tool's orientation in the programs.
  position_mm: [5, -10, 165]
  rpy_deg: [-40, 75, 120]
gripper:
  description: >-
    Two-finger parallel gripper (Schunk PGN-plus 100 class) on a 20 mm adapter plate, with
    fingers closed on a pipe of up to 20 mm OD.
  collision:
    - {name: gripper_body, box: {size_mm: [80, 100, 90]}, pose: {position_mm: [0, 0, 45], rpy_deg: [0, 0, 0]}}
    - {name: finger_left, box: {size_mm: [20, 15, 90]}, pose: {position_mm: [0, 17.5, 135], rpy_deg: [0, 0, 0]}}
    - {name: finger_right, box: {size_mm: [20, 15, 90]}, pose: {position_mm: [0, -17.5, 135], rpy_deg: [0, 0, 0]}}
ik:
  model: ur
  ur: {d1_mm: 180.7, a2_mm: -612.7, a3_mm: -571.55, d4_mm: 174.15, d5_mm: 119.85, d6_mm: 116.55}
controller:
  # Test convention: signs and offsets that differ from the URDF, to exercise the mapping.
  vendor: ur
  joint_signs: [1, -1, 1, 1, -1, 1]
  joint_offsets_deg: [0, 0, 0, 0, 0, 45]
  gripper_output: 3
