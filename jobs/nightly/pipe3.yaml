# Nightly copy of jobs/pipe3.yaml (references are relative to this file).
# Paper Pipe3 (Fig. 11b): eight copper sections with junctions at N2 and N4.
# Carried from the fixture table to the brazing jig: lifted 260 mm, turned 90 deg about
# the vertical, tilted 30 deg and moved 1.15 m along the container.
id: pipe3-fiab
description: "Paper Pipe3 (Fig. 11b): eight copper sections with junctions at N2 and N4."
robot: ../robots/abb_irb2400_10.yaml
cell: ../cells/fiab.yaml
pipe:
  materials:
    - {name: copper, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}
  nodes:
    - {id: N1, xyz_mm: [0, 0, 0]}
    - {id: N2, xyz_mm: [200, 0, 0]}
    - {id: N3, xyz_mm: [200, 150, 0]}
    - {id: N4, xyz_mm: [200, 150, 200]}
    - {id: N5, xyz_mm: [400, 150, 200]}
    - {id: N6, xyz_mm: [200, 550, 200]}
    - {id: N7, xyz_mm: [200, 550, 50]}
    - {id: N8, xyz_mm: [300, 550, 50]}
    - {id: N9, xyz_mm: [200, 0, -50]}
  sections:
    - {id: S1, from: N1, to: N2, od_mm: 12, id_mm: 10, material: copper}
    - {id: S2, from: N2, to: N3, od_mm: 12, id_mm: 10, material: copper}
    - {id: S3, from: N3, to: N4, od_mm: 12, id_mm: 10, material: copper}
    - {id: S4, from: N4, to: N5, od_mm: 12, id_mm: 10, material: copper}
    - {id: S5, from: N4, to: N6, od_mm: 12, id_mm: 10, material: copper}
    - {id: S6, from: N6, to: N7, od_mm: 12, id_mm: 10, material: copper}
    - {id: S7, from: N7, to: N8, od_mm: 12, id_mm: 10, material: copper}
    - {id: S8, from: N2, to: N9, od_mm: 12, id_mm: 10, material: copper}
trajectory:
  - {position_mm: [1200, -925, 666], rpy_deg: [0, 0, 0]}
  - {position_mm: [1200, -925, 796], rpy_deg: [0, 0, 0]}
  - {position_mm: [1200, -925, 926], rpy_deg: [0, 0, 0]}
  - {position_mm: [1392.857, -742.857, 924.571], rpy_deg: [0, 4.286, 12.857]}
  - {position_mm: [1585.714, -560.714, 923.143], rpy_deg: [0, 8.571, 25.714]}
  - {position_mm: [1778.571, -378.571, 921.714], rpy_deg: [0, 12.857, 38.571]}
  - {position_mm: [1971.429, -196.429, 920.286], rpy_deg: [0, 17.143, 51.429]}
  - {position_mm: [2164.286, -14.286, 918.857], rpy_deg: [0, 21.429, 64.286]}
  - {position_mm: [2357.143, 167.857, 917.429], rpy_deg: [0, 25.714, 77.143]}
  - {position_mm: [2550, 350, 916], rpy_deg: [0, 30, 90]}
  - {position_mm: [2550, 350, 766], rpy_deg: [0, 30, 90]}
grid: {len_step_mm: 1, phi_step_deg: 1}
objective:
  ahp: [[1, 6, 2], ["1/6", 1, "1/4"], ["1/2", 4, 1]]
optimiser: {algorithm: bees, strategy: str3, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
export: [rapid, csv, report]
