# Test robot for the export tests: kuka_kr6_r700_sixx.yaml with a non-trivial controller convention.
# KUKA KR 6 R700 sixx (KR AGILUS) hanging from the FIAB overhead rail.
name: kuka_kr6_r700_sixx_conv
description: KUKA KR 6 R700 sixx (6 kg, 0.7 m reach), ceiling mounted on the rail carriage.
urdf: ../../../jobs/robots/urdf/kuka_kr6_r700_sixx.urdf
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
  model: opw
  opw: {a1_mm: 25, a2_mm: -35, b_mm: 0, c1_mm: 400, c2_mm: 315, c3_mm: 365, c4_mm: 80}
  joint_signs: [-1, 1, 1, -1, 1, -1]
  joint_offsets_deg: [0, -90, 0, 0, 0, 0]
controller:
  # Test convention: signs and offsets that differ from the URDF, to exercise the mapping.
  vendor: kuka
  joint_signs: [-1, 1, 1, -1, 1, -1]
  joint_offsets_deg: [0, -90, 90, 0, 0, 0]
  gripper_output: 7
