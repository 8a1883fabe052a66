# Pipe1 on the KUKA KR 16-2 instead of the ABB IRB 2400, with its approach and retreat checked.
# Paper Pipe1 (Fig. 2/5): six copper sections with a T-junction at N4.
# From the fixture table 1.35 m along the container and up to the jig: lifted 260 mm, turned
# 90 deg about the vertical (45 along, 45 up), tilted 30 deg on the way up.
id: pipe1-kuka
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
  - {position_mm: [1450, -637.5, 876], rpy_deg: [0, 0, 11.25]}
  - {position_mm: [1700, -625, 876], rpy_deg: [0, 0, 22.5]}
  - {position_mm: [1950, -612.5, 876], rpy_deg: [0, 0, 33.75]}
  - {position_mm: [2200, -600, 876], rpy_deg: [0, 0, 45]}
  - {position_mm: [2287.5, -362.5, 873.5], rpy_deg: [0, 7.5, 56.25]}
  - {position_mm: [2375, -125, 871], rpy_deg: [0, 15, 67.5]}
  - {position_mm: [2462.5, 112.5, 868.5], rpy_deg: [0, 22.5, 78.75]}
  - {position_mm: [2550, 350, 866], rpy_deg: [0, 30, 90]}
  - {position_mm: [2550, 350, 716], rpy_deg: [0, 30, 90]}
grid: {len_step_mm: 1, phi_step_deg: 1}
objective:
  ahp: [[1, 6, 2], ["1/6", 1, "1/4"], ["1/2", 4, 1]]
# Str4 rather than the paper's Str3: on this order Str3 reaches the certified optimum in 301 of
# 450 runs (seeds 101-150, jobs/benchmark/held_out_optima.yaml), Str4 in over 420, and Str3's
# seed 1 ends in the other feasible region, S4:26:160, where the move from home to the
# pre-grasp passes the fixture table inside the safety distance (no program).
optimiser: {algorithm: bees, strategy: str4, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
export: [krl, ros, csv, report]
