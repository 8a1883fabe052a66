# Paper Pipe1 (Fig. 2/5) carried from the fixture table to the pressure tester, 2.55 m along
# the container: lifted off the supports, raised over the cabinets and swung round the brazing
# station, then set down 80 mm above the tester. From the carriage's plate at 0 the release is
# out of the arm's reach, so the robot has to travel on the rail with the pipe: the carriage is
# free, its position chosen per waypoint (every 200 mm of the travel, the default).
id: pipe1-transfer
description: "Paper Pipe1 (Fig. 2/5): six copper sections with a T-junction at N4."
robot: ../robots/abb_irb2400_10.yaml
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
# Str4 rather than the paper's Str3: the optimum's theta = 0 twin (the same total in exact
# arithmetic) is infeasible, its move from home to the pre-grasp passing the fixture table inside
# the safety distance, and Str3's seed 1 ends 0.16% above the optimum (S1:70:-50:0).
optimiser: {algorithm: bees, strategy: str4, seed: 1}
collision: {safety_distance_mm: 10, max_joint_step_deg: 1}
fea: {max_element_mm: 25}
carriage: {free: {}}
export: [rapid, ros, csv, report]
# Lifted 200 mm off the tester after the release, so that the way home along the rail clears it.
approach: {distance_mm: 200}
