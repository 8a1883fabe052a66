# A small elbow assembly on the brazing bench, for the KUKA KR 6 R700 sixx standing on the table:
# lifted off its rests, turned 90 deg about the vertical and set down beside the jig.
id: elbow-kr6-bench
description: "Copper elbow with a riser: three 12 mm sections, 150 + 100 + 80 mm."
robot: ../robots/kuka_kr6_r700_sixx.yaml
cell: ../cells/bench.yaml
pipe:
  materials:
    - {name: copper, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}
  nodes:
    - {id: N1, xyz_mm: [0, 0, 0]}
    - {id: N2, xyz_mm: [150, 0, 0]}
    - {id: N3, xyz_mm: [150, 100, 0]}
    - {id: N4, xyz_mm: [150, 100, 80]}
  sections:
    - {id: S1, from: N1, to: N2, od_mm: 12, id_mm: 10, material: copper}
    - {id: S2, from: N2, to: N3, od_mm: 12, id_mm: 10, material: copper}
    - {id: S3, from: N3, to: N4, od_mm: 12, id_mm: 10, material: copper}
trajectory:
  - {position_mm: [425, -300, 816], rpy_deg: [0, 0, 0]}
  - {position_mm: [425, -300, 916], rpy_deg: [0, 0, 0]}
  - {position_mm: [450, -150, 936], rpy_deg: [0, 0, 30]}
  - {position_mm: [475, 0, 936], rpy_deg: [0, 0, 60]}
  - {position_mm: [500, 150, 936], rpy_deg: [0, 0, 90]}
  - {position_mm: [500, 150, 856], rpy_deg: [0, 0, 90]}
grid: {len_step_mm: 1, phi_step_deg: 1}
optimiser: {algorithm: bees, strategy: str3, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
export: [krl, ros, csv, report]
