# Certified optima of the rail transfers (jobs/nightly/pipe1-transfer.yaml on the ABB IRB 2400 and
# pipe1-transfer-kuka.yaml on the KUKA KR 16-2: paper Pipe1 carried 2.55 m along the FIAB with
# the carriage free, on the 10 mm x 10 deg x {0, 180} grid), recorded as
# jobs/benchmark/known_optima.yaml records the paper pipes'. Produced with evaluator version 4 by
#   build/pipegrasp run jobs/nightly/<order> --algo exhaustive --cache off --threads 2
# (the ABB's 7.6 s on 2 cores; the KUKA's 112 s, 220 s of CPU: its A4 and A6 turn twice, four
# times the vertices per carriage position). With the carriage locked at the robot_mount no
# grasp of the ABB's grid reaches every waypoint (tests/evaluate/wrapped_evaluation_test.cpp,
# Rail.*).
optima:
  - order: pipe1-transfer.yaml
    id: pipe1-transfer
    grasp: "S1:80:-50:180"
    total: 17.036076271577095
    grid_size: 9432
    reachable: 7418
    near_optimal_count: 1
    near_optimal: "S1 len 80 mm x phi -50 deg, theta 180 (its theta 0 twin: the move from home to the pre-grasp passes the fixture table inside the safety distance)"
  - order: pipe1-transfer-kuka.yaml
    id: pipe1-transfer-kuka
    grasp: "S5:330:-110:0"
    total: 39.955990569114356
    grid_size: 9432
    reachable: 8628
    near_optimal_count: 2
    near_optimal: "S5 len 330 mm x phi -110 deg, theta 0/180"
