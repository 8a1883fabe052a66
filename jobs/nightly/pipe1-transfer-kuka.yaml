# The rail transfer of pipe1-transfer.yaml on the KUKA KR 16-2: paper Pipe1 carried from the
# fixture table to the pressure tester, 2.55 m along the container, the carriage free (its
# position chosen per waypoint, every 200 mm of the travel, the default). Its KRL program drives
# the rail as E1.
id: pipe1-transfer-kuka
description: "Paper Pipe1 (Fig. 2/5): six copper sections with a T-junction at N4."
robot: ../robots/kuka_kr16_2.yaml
cell: ../cells/fiab.yaml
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
  - {position_mm: [1550, -450, 1000], rpy_deg: [0, 0, 0]}
  - {position_mm: [1950, -200, 1100], rpy_deg: [0, 0, 0]}
  - {position_mm: [2350, 50, 1200], rpy_deg: [0, 0, 0]}
  - {position_mm: [2750, 250, 1250], rpy_deg: [0, 0, 0]}
  - {position_mm: [3150, 450, 1250], rpy_deg: [0, 0, 0]}
  - {position_mm: [3550, 600, 1250], rpy_deg: [0, 0, 0]}
  - {position_mm: [3750, 650, 1250], rpy_deg: [0, 0, 0]}
  - {position_mm: [3750, 650, 1180], rpy_deg: [0, 0, 0]}
grid: {len_step_mm: 10, phi_step_deg: 10}
objective:
  ahp: [[1, 6, 2], ["1/6", 1, "1/4"], ["1/2", 4, 1]]
optimiser: {algorithm: bees, strategy: str3, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
carriage: {free: {}}
export: [krl, ros, csv, report]
# Lifted 200 mm off the tester after the release, so that the way home along the rail clears it.
approach: {distance_mm: 200}
