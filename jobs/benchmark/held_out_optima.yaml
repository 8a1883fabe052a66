# Certified optima of two nightly orders that Str4 (the Bees Algorithm's bounded strategy) was not
# tuned on, for checking it away from the paper's pipes and seeds:
#   build/pipegrasp bench paper --orders jobs/nightly --optima jobs/benchmark/held_out_optima.yaml \
#     --pipes elbow-kr6-bench,pipe1-kuka --algorithms bees --strategies str3,str4 --first-seed 101 --no-single-ik
# Recorded as jobs/benchmark/known_optima.yaml records the paper pipes', with evaluator version 4, by
#   build/pipegrasp run jobs/nightly/<order> --algo exhaustive --cache off --threads 2
# (2.2 s and 13 s on 2 cores). Both check approaches (approach.checked, the default).
optima:
  - order: elbow-kr6-bench.yaml
    id: elbow-kr6-bench
    grasp: "S1:99:-63:180"
    total: 4.045135813748962
    grid_size: 239760
    reachable: 124206
    near_optimal_count: 18
    near_optimal: "S1 len 98-99 mm x phi -64..-57 deg, theta 0/180"
  - order: pipe1-kuka.yaml
    id: pipe1-kuka
    grasp: "S3:38:178:0"
    total: 7.304361163803595
    grid_size: 904320
    reachable: 501894
    near_optimal_count: 8
    near_optimal: "S3 len 35-38 mm x phi 178 deg, theta 0/180"
