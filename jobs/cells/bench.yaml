# A brazing bench cell: a table with the robot standing on it, a pipe rest and a jig beside it.
# World frame: origin on the floor under the middle of the table's back edge, x along the table
# towards its front, y across it, z up. Millimetres and degrees.
id: bench
description: >-
  Workbench cell for small assemblies: a floor-standing table (1200 x 800 mm, 750 mm high) with
  the robot on its back edge, two pipe supports on the left and a jig post on the right.
robot_mount:
  # The mounting plate on the table top. Robot files hang their robot under the plate (mounting
  # rpy 180 deg about x); a plate turned the same way stands it upright on the table.
  position_mm: [150, 0, 750]
  rpy_deg: [180, 0, 0]
fixture: [rest_a, rest_b]
allowed_collisions:
  - [table, base_link]
obstacles:
  - {name: floor, box: {size_mm: [4000, 4000, 20]}, pose: {position_mm: [600, 0, -10], rpy_deg: [0, 0, 0]}}
  - {name: back_wall, box: {size_mm: [20, 4000, 2400]}, pose: {position_mm: [-310, 0, 1200], rpy_deg: [0, 0, 0]}}
  - {name: table, box: {size_mm: [1200, 800, 750]}, pose: {position_mm: [600, 0, 375], rpy_deg: [0, 0, 0]}}
  # The pipe rests on two supports at waypoint 0.
  - {name: rest_a, box: {size_mm: [30, 200, 60]}, pose: {position_mm: [440, -260, 780], rpy_deg: [0, 0, 0]}}
  - {name: rest_b, box: {size_mm: [30, 200, 60]}, pose: {position_mm: [560, -260, 780], rpy_deg: [0, 0, 0]}}
  # The brazing jig: a post the assembly is set down beside.
  - {name: jig_post, cylinder: {radius_mm: 15, length_mm: 200}, pose: {position_mm: [650, 330, 850], rpy_deg: [0, 0, 0]}}
