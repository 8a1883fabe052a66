# Certified optimum of the rail transfer (jobs/nightly/pipe1-transfer.yaml: paper Pipe1 carried
# 2.55 m along the FIAB with the carriage free, on its 10 mm x 10 deg x {0, 180} grid), recorded
# as jobs/benchmark/known_optima.yaml records the paper pipes'. Produced with evaluator version 2 by
#   build/pipegrasp run jobs/nightly/pipe1-transfer.yaml --algo exhaustive --cache off
# (67 s on 2 cores). With the carriage locked at the robot_mount no grasp of the grid reaches
# every waypoint (tests/evaluate/wrapped_evaluation_test.cpp, Rail.*).
optima:
  - order: pipe1-transfer.yaml
    id: pipe1-transfer
    grasp: "S1:80:-50:0"
    total: 17.0360762715771
    grid_size: 9432
    reachable: 7418
    near_optimal_count: 2
    near_optimal: "S1 len 80 mm x phi -50 deg, theta 0/180"
