# Certified optima of the paper's three pipes in the FIAB cell: the known optima the
# benchmark measures success against (within 0.1% of `total`). Produced with evaluator
# version 4 by
#   build/pipegrasp run jobs/pipeN.yaml --algo exhaustive --cache off --threads 2
# which searches the whole 1 mm x 1 deg x {0, 180} grid (4.6 s, 4.4 s and 8.6 s on 2 cores).
# `near_optimal` describes the grasps within 0.1% of the optimum (near_optimal_count of them,
# in theta = 0/180 pairs: the gripper is symmetric): each set is one neighbourhood. `survey`
# is from `--survey` (every reachable grasp evaluated in full).
optima:
  - order: pipe1.yaml
    id: pipe1-fiab
    grasp: "S3:49:-152:0"
    total: 6.221723501984921
    grid_size: 904320
    reachable: 263200
    near_optimal_count: 322
    near_optimal: "S3 len 26-76 mm x phi -153..-150 deg (one band), theta 0/180"
    survey: "62852 feasible (6.95%) in 3 regions of 35516, 26026 and 1310 grasps"
  - order: pipe2.yaml
    id: pipe2-fiab
    grasp: "S4:30:163:0"
    total: 7.090170107719508
    grid_size: 795600
    reachable: 251334
    near_optimal_count: 372
    near_optimal: "S4 len 26-38 mm x phi 155..-175 deg (one patch through +-180), theta 0/180"
    survey: "70498 feasible (8.86%) in 7 regions of 34656, 23814, 8398, 3506, 68, 38 and 18 grasps"
  - order: pipe3.yaml
    id: pipe3-fiab
    grasp: "S7:26:-177:0"
    total: 10.673933952802805
    grid_size: 1049760
    reachable: 274360
    near_optimal_count: 6
    near_optimal: "S7 len 26 mm x phi -179..-177 deg, theta 0/180"
    survey: "25760 feasible (2.45%) in 7 regions of 9866, 8824, 2904, 2616, 1480, 68 and 2 grasps"
