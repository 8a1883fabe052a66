# Test robot for the export tests: abb_convention.yaml without the gripper's mass (RAPID refuses it).
# ABB IRB 2400-10 hanging from the FIAB overhead rail: the default robot.
name: abb_irb2400_10_massless
description: ABB IRB 2400-10 (10 kg, 1.55 m reach), inverted on the rail carriage.
urdf: ../../../jobs/robots/urdf/abb_irb2400.urdf
base_link: base_link
tip_link: tool0
mounting:
  # Upside down under the cell's robot mount plate.
  position_mm: [0, 0, 0]
  rpy_deg: [180, 0, 0]
flange_to_tcp:
  # Midway between the closed fingertips: z is the approach, y the direction the fingers close.
  position_mm: [0, 0, 165]
  rpy_deg: [0, 0, 0]
gripper:
  description: >-
    Two-finger parallel gripper (Schunk PGN-plus 100 class) on a 20 mm adapter plate, with
    fingers closed on a pipe of up to 20 mm OD.
  collision:
    - {name: gripper_body, box: {size_mm: [80, 100, 90]}, pose: {position_mm: [0, 0, 45], rpy_deg: [0, 0, 0]}}
    - {name: finger_left, box: {size_mm: [20, 15, 90]}, pose: {position_mm: [0, 17.5, 135], rpy_deg: [0, 0, 0]}}
    - {name: finger_right, box: {size_mm: [20, 15, 90]}, pose: {position_mm: [0, -17.5, 135], rpy_deg: [0, 0, 0]}}
ik:
  model: opw
  opw: {a1_mm: 100, a2_mm: -135, b_mm: 0, c1_mm: 615, c2_mm: 705, c3_mm: 755, c4_mm: 85}
  joint_signs: [1, 1, 1, 1, 1, 1]
  joint_offsets_deg: [0, 0, -90, 0, 0, 0]
controller:
  # Test convention: signs and offsets that differ from the URDF, to exercise the mapping.
  vendor: abb
  joint_signs: [-1, 1, -1, 1, -1, 1]
  joint_offsets_deg: [90, 0, 0, 0, 0, 180]
  gripper_output: 12
