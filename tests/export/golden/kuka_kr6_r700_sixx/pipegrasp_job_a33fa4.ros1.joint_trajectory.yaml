# ROS 1 trajectory_msgs/JointTrajectory pipegrasp_job_a33fa4 for kuka_kr6_r700_sixx, written by pipegrasp 9.8.7
# order pipegrasp-job, input hash 0123456789abcdef0123456789abcdef
# Positions are URDF joint values (rad). The robot must stand at the first point when
# the trajectory starts. The gripper is not part of the message: it closes and opens
# while the robot holds still between two points with equal positions.
header:
  seq: 0
  stamp: {secs: 0, nsecs: 0}
  frame_id: ""
joint_names: ["joint_a1", "joint_a2", "joint_a3", "joint_a4", "joint_a5", "joint_a6"]
points:
  # move 0: home
  - positions: [0.200000000, -0.700000000, 0.800000000, -0.500000000, 0.900000000, -0.600000000]
    time_from_start: {secs: 0, nsecs: 0}
  # move 1: pre_grasp
  - positions: [0.312345679, -0.623456789, 0.684567890, -0.645678901, 0.856789012, -0.867890123]
    time_from_start: {secs: 0, nsecs: 316000000}
  # move 2: approach
  - positions: [0.312345679, -0.523456789, 0.609567890, -0.645678901, 0.806789012, -0.867890123]
    time_from_start: {secs: 0, nsecs: 593000000}
  # move 3: grasp
  - positions: [0.312345679, -0.423456789, 0.534567890, -0.645678901, 0.756789012, -0.867890123]
    time_from_start: {secs: 0, nsecs: 870000000}
  # move 3: grasp, holding while the gripper closes
  - positions: [0.312345679, -0.423456789, 0.534567890, -0.645678901, 0.756789012, -0.867890123]
    time_from_start: {secs: 1, nsecs: 370000000}
  # move 4: carry
  - positions: [0.363580247, -0.455802468, 0.578024679, -0.581111010, 0.701110100, -0.791101000]
    time_from_start: {secs: 1, nsecs: 568000000}
  # move 5: carry
  - positions: [0.414814815, -0.488148147, 0.621481468, -0.516543119, 0.645431188, -0.714311877]
    time_from_start: {secs: 1, nsecs: 766000000}
  # move 6: carry
  - positions: [0.466049383, -0.520493826, 0.664938257, -0.451975228, 0.589752275, -0.637522753]
    time_from_start: {secs: 1, nsecs: 964000000}
  # move 7: release
  - positions: [0.517283950, -0.552839505, 0.708395047, -0.387407336, 0.534073363, -0.560733630]
    time_from_start: {secs: 2, nsecs: 162000000}
  # move 7: release, holding while the gripper opens
  - positions: [0.517283950, -0.552839505, 0.708395047, -0.387407336, 0.534073363, -0.560733630]
    time_from_start: {secs: 2, nsecs: 662000000}
  # move 8: retreat
  - positions: [0.517283950, -0.652839505, 0.778395047, -0.387407336, 0.534073363, -0.560733630]
    time_from_start: {secs: 2, nsecs: 939000000}
  # move 9: retreat
  - positions: [0.217283950, -0.802839505, 0.908395047, 0.000000000, 0.534073363, 0.000000000]
    time_from_start: {secs: 3, nsecs: 422000000}
  # move 10: home
  - positions: [0.200000000, -0.700000000, 0.800000000, -0.500000000, 0.900000000, -0.600000000]
    time_from_start: {secs: 3, nsecs: 973000000}
