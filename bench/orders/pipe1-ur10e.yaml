# Benchmark order: jobs/nightly/pipe1-ur10e.yaml without its last waypoint (the lowering at the
# jig, 150 mm below the UR10e's reach there), so that every waypoint is reachable, and with the
# approach planned but not checked, as in jobs/pipe1.yaml, the ABB order it is compared with.
# Paper Pipe1 (Fig. 2/5): six copper sections with a T-junction at N4.
# Carried from the fixture table to the brazing jig: lifted 260 mm, turned 90 deg about
# the vertical, tilted 30 deg and moved 1.15 m along the container.
id: pipe1-ur10e-bench
description: "Paper Pipe1 (Fig. 2/5): six copper sections with a T-junction at N4."
robot: ../../jobs/robots/ur10e.yaml
cell: ../../jobs/cells/fiab.yaml
pipe:
  materials:
    - {name: copper, density_kg_m3: 8960, youngs_modulus_gpa: 110, shear_modulus_gpa: 40}
  nodes:
    - {id: N1, xyz_mm: [0, 0, 0]}
    - {id: N2, xyz_mm: [200, 0, 0]}
    - {id: N3, xyz_mm: [200, 200, 0]}
    - {id: N4, xyz_mm: [200, 200, 150]}
    - {id: N5, xyz_mm: [400, 200, 150]}
    - {id: N6, xyz_mm: [200, -200, 150]}
    - {id: N7, xyz_mm: [200, -200, 250]}
  sections:
    - {id: S1, from: N1, to: N2, od_mm: 12, id_mm: 10, material: copper}
    - {id: S2, from: N2, to: N3, od_mm: 12, id_mm: 10, material: copper}
    - {id: S3, from: N3, to: N4, od_mm: 12, id_mm: 10, material: copper}
    - {id: S4, from: N4, to: N5, od_mm: 12, id_mm: 10, material: copper}
    - {id: S5, from: N4, to: N6, od_mm: 12, id_mm: 10, material: copper}
    - {id: S6, from: N6, to: N7, od_mm: 12, id_mm: 10, material: copper}
trajectory:
  - {position_mm: [1200, -650, 616], rpy_deg: [0, 0, 0]}
  - {position_mm: [1200, -650, 746], rpy_deg: [0, 0, 0]}
  - {position_mm: [1200, -650, 876], rpy_deg: [0, 0, 0]}
  - {position_mm: [1392.857, -507.143, 874.571], rpy_deg: [0, 4.286, 12.857]}
  - {position_mm: [1585.714, -364.286, 873.143], rpy_deg: [0, 8.571, 25.714]}
  - {position_mm: [1778.571, -221.429, 871.714], rpy_deg: [0, 12.857, 38.571]}
  - {position_mm: [1971.429, -78.571, 870.286], rpy_deg: [0, 17.143, 51.429]}
  - {position_mm: [2164.286, 64.286, 868.857], rpy_deg: [0, 21.429, 64.286]}
  - {position_mm: [2357.143, 207.143, 867.429], rpy_deg: [0, 25.714, 77.143]}
  - {position_mm: [2550, 350, 866], rpy_deg: [0, 30, 90]}
grid: {len_step_mm: 1, phi_step_deg: 1}
objective:
  ahp: [[1, 6, 2], ["1/6", 1, "1/4"], ["1/2", 4, 1]]
optimiser: {algorithm: bees, strategy: str3, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
export: [urscript, csv, report]
approach: {checked: false}
