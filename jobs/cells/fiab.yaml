# The Factory-In-A-Box cell: the inside of a 20 ft shipping container (5.90 x 2.35 x 2.39 m).
# World frame: origin on the floor at the middle of the closed end wall, x along the container
# towards the doors, y across it, z up. Millimetres and degrees.
id: fiab
description: >-
  Overhead-rail robot between the pipe fixture table and the brazing jig, with the bending
  machine, cabinets and the container walls close around it.
robot_mount:
  # The rail carriage's mounting plate, 140 mm below the ceiling. The robot file turns the
  # robot base upside down on it.
  position_mm: [2000, 0, 2250]
  rpy_deg: [0, 0, 0]
# The carriage runs on the overhead rail from 1 m before the end wall to 0.5 m before the
# doors; robot_mount is its plate at carriage position 0. An order locks the carriage (by default
# at 0) or lets pipegrasp choose its position per waypoint.
rail:
  direction: [1, 0, 0]
  travel_mm: [-1000, 3400]
  max_speed_mm_s: 1000
  max_acceleration_mm_s2: 2000
  carriage:
    # The carriage's plate between the rail and the robot's mounting flange.
    - {name: carriage, box: {size_mm: [500, 300, 20]}, pose: {position_mm: [0, 0, 10], rpy_deg: [0, 0, 0]}}
fixture: [fixture_support_a, fixture_support_b]
allowed_collisions:
  - [rail, base_link]
  - [rail, carriage]
  - [carriage, base_link]
obstacles:
  # Container shell (20 mm panels outside the clear inner space).
  - {name: floor, box: {size_mm: [5900, 2350, 20]}, pose: {position_mm: [2950, 0, -10], rpy_deg: [0, 0, 0]}}
  - {name: ceiling, box: {size_mm: [5900, 2350, 20]}, pose: {position_mm: [2950, 0, 2400], rpy_deg: [0, 0, 0]}}
  - {name: wall_north, box: {size_mm: [5900, 20, 2390]}, pose: {position_mm: [2950, 1185, 1195], rpy_deg: [0, 0, 0]}}
  - {name: wall_south, box: {size_mm: [5900, 20, 2390]}, pose: {position_mm: [2950, -1185, 1195], rpy_deg: [0, 0, 0]}}
  - {name: wall_end, box: {size_mm: [20, 2350, 2390]}, pose: {position_mm: [-10, 0, 1195], rpy_deg: [0, 0, 0]}}
  - {name: doors, box: {size_mm: [20, 2350, 2390]}, pose: {position_mm: [5910, 0, 1195], rpy_deg: [0, 0, 0]}}
  # The overhead rail the robot hangs from, full length of the container.
  - {name: rail, box: {size_mm: [5900, 160, 120]}, pose: {position_mm: [2950, 0, 2330], rpy_deg: [0, 0, 0]}}
  # Fixture table with two pipe supports; the pipe rests on the supports at waypoint 0.
  - {name: fixture_table, box: {size_mm: [800, 600, 550]}, pose: {position_mm: [1350, -750, 275], rpy_deg: [0, 0, 0]}}
  - {name: fixture_support_a, box: {size_mm: [40, 400, 60]}, pose: {position_mm: [1200, -750, 580], rpy_deg: [0, 0, 0]}}
  - {name: fixture_support_b, box: {size_mm: [40, 400, 60]}, pose: {position_mm: [1500, -750, 580], rpy_deg: [0, 0, 0]}}
  # Brazing station: bench with a jig frame of two posts and a crossbar.
  - {name: brazing_bench, box: {size_mm: [700, 500, 550]}, pose: {position_mm: [2750, 850, 275], rpy_deg: [0, 0, 0]}}
  - {name: jig_post_a, cylinder: {radius_mm: 20, length_mm: 350}, pose: {position_mm: [2450, 1050, 725], rpy_deg: [0, 0, 0]}}
  - {name: jig_post_b, cylinder: {radius_mm: 20, length_mm: 350}, pose: {position_mm: [3050, 1050, 725], rpy_deg: [0, 0, 0]}}
  - {name: jig_crossbar, cylinder: {radius_mm: 15, length_mm: 640}, pose: {position_mm: [2750, 1050, 900], rpy_deg: [0, 90, 0]}}
  - {name: torch_head, sphere: {radius_mm: 60}, pose: {position_mm: [3150, 700, 850], rpy_deg: [0, 0, 0]}}
  # Machines and cabinets that make the space tight.
  - {name: pipe_bender, box: {size_mm: [1800, 1000, 1400]}, pose: {position_mm: [4800, -600, 700], rpy_deg: [0, 0, 0]}}
  - {name: cabinet_end, box: {size_mm: [600, 800, 2000]}, pose: {position_mm: [300, 700, 1000], rpy_deg: [0, 0, 0]}}
  - {name: cabinet_north, box: {size_mm: [600, 400, 1800]}, pose: {position_mm: [1000, 950, 900], rpy_deg: [0, 0, 0]}}
  - {name: cabinet_south, box: {size_mm: [900, 450, 1600]}, pose: {position_mm: [2650, -950, 800], rpy_deg: [0, 0, 0]}}
  - {name: pressure_tester, box: {size_mm: [700, 600, 1100]}, pose: {position_mm: [3900, 850, 550], rpy_deg: [0, 0, 0]}}
  - {name: cable_duct, cylinder: {radius_mm: 60, length_mm: 5900}, pose: {position_mm: [2950, 1050, 2250], rpy_deg: [0, 90, 0]}}
