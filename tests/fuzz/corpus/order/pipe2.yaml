# Paper Pipe2 (Fig. 11a): a five-section copper chain.
# From the fixture table 1.35 m along the container and up to the jig: lifted 260 mm, turned
# 90 deg about the vertical (45 along, 45 up), tilted 30 deg on the way up.
id: pipe2-fiab
description: "Paper Pipe2 (Fig. 11a): a five-section copper chain."
robot: robots/abb_irb2400_10.yaml
cell: cells/fiab.yaml
pipe:
  materials:
    - {name: copper, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}
  nodes:
    - {id: N1, xyz_mm: [0, 0, 0]}
    - {id: N2, xyz_mm: [200, 0, 0]}
    - {id: N3, xyz_mm: [200, 0, 200]}
    - {id: N4, xyz_mm: [200, 300, 200]}
    - {id: N5, xyz_mm: [400, 300, 200]}
    - {id: N6, xyz_mm: [400, 300, 0]}
  sections:
    - {id: S1, from: N1, to: N2, od_mm: 12, id_mm: 10, material: copper}
    - {id: S2, from: N2, to: N3, od_mm: 12, id_mm: 10, material: copper}
    - {id: S3, from: N3, to: N4, od_mm: 12, id_mm: 10, material: copper}
    - {id: S4, from: N4, to: N5, od_mm: 12, id_mm: 10, material: copper}
    - {id: S5, from: N5, to: N6, od_mm: 12, id_mm: 10, material: copper}
trajectory:
  - {position_mm: [1200, -800, 616], rpy_deg: [0, 0, 0]}
  - {position_mm: [1200, -800, 746], rpy_deg: [0, 0, 0]}
  - {position_mm: [1200, -800, 876], rpy_deg: [0, 0, 0]}
  - {position_mm: [1450, -762.5, 876], rpy_deg: [0, 0, 11.25]}
  - {position_mm: [1700, -725, 876], rpy_deg: [0, 0, 22.5]}
  - {position_mm: [1950, -687.5, 876], rpy_deg: [0, 0, 33.75]}
  - {position_mm: [2200, -650, 876], rpy_deg: [0, 0, 45]}
  - {position_mm: [2287.5, -400, 873.5], rpy_deg: [0, 7.5, 56.25]}
  - {position_mm: [2375, -150, 871], rpy_deg: [0, 15, 67.5]}
  - {position_mm: [2462.5, 100, 868.5], rpy_deg: [0, 22.5, 78.75]}
  - {position_mm: [2550, 350, 866], rpy_deg: [0, 30, 90]}
  - {position_mm: [2550, 350, 716], rpy_deg: [0, 30, 90]}
grid: {len_step_mm: 1, phi_step_deg: 1}
objective:
  ahp: [[1, 6, 2], ["1/6", 1, "1/4"], ["1/2", 4, 1]]
optimiser: {algorithm: bees, strategy: str3, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
export: [rapid, csv, report]
# The paper's Function 1 has no approach or retreat constraint, and the benchmark measures the
# paper's method: approaches are planned for the report but not checked. Production orders
# (jobs/nightly/) check them.
approach: {checked: false}
