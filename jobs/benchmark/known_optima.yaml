# Certified optima of the paper's three pipes in the FIAB cell: the known optima the
# benchmark measures success against (within 0.1% of `total`). Produced with evaluator
# version 2 (approach and retreat checked) by
#   build/pipegrasp run jobs/pipeN.yaml --algo exhaustive --cache off
# which searches the whole 1 mm x 1 deg x {0, 180} grid. `near_optimal` lists every grasp
# within 0.1% of the optimum: each set is one small neighbourhood, in pairs of theta = 0/180
# (the gripper is symmetric, so both flips cost the same).
optima:
  - order: pipe1.yaml
    id: pipe1-fiab
    grasp: "S5:90:120:0"
    total: 7.013882848689689
    grid_size: 904320
    reachable: 216092
    near_optimal:
      - {grasp: "S5:90:120:0", total: 7.013882848689689}
      - {grasp: "S5:90:120:180", total: 7.013882848689689}
      - {grasp: "S5:89:120:0", total: 7.0185828671320944}
      - {grasp: "S5:89:120:180", total: 7.018582867132096}
  - order: pipe2.yaml
    id: pipe2-fiab
    grasp: "S4:26:160:0"
    total: 8.054335985354058
    grid_size: 795600
    reachable: 207634
    near_optimal:
      - {grasp: "S4:26:160:0", total: 8.054335985354058}
      - {grasp: "S4:26:160:180", total: 8.054335985354058}
      - {grasp: "S4:27:160:0", total: 8.057882726284577}
      - {grasp: "S4:27:160:180", total: 8.057882726284577}
      - {grasp: "S4:28:160:0", total: 8.061450952978399}
      - {grasp: "S4:28:160:180", total: 8.061450952978399}
  - order: pipe3.yaml
    id: pipe3-fiab
    grasp: "S3:79:-147:0"
    total: 8.930582880461994
    grid_size: 1049760
    reachable: 240588
    near_optimal:
      - {grasp: "S3:79:-147:0", total: 8.930582880461994}
      - {grasp: "S3:79:-147:180", total: 8.930582880461996}
      - {grasp: "S3:80:-148:0", total: 8.931012016040714}
      - {grasp: "S3:80:-148:180", total: 8.931012016040714}
      - {grasp: "S3:78:-147:0", total: 8.932088128325175}
      - {grasp: "S3:78:-147:180", total: 8.932088128325175}
      - {grasp: "S3:79:-148:0", total: 8.932158233251926}
      - {grasp: "S3:79:-148:180", total: 8.932158233251927}
      - {grasp: "S3:78:-148:0", total: 8.933340042459525}
      - {grasp: "S3:78:-148:180", total: 8.933340042459525}
      - {grasp: "S3:77:-147:0", total: 8.933631046937744}
      - {grasp: "S3:77:-147:180", total: 8.933631046937744}
      - {grasp: "S3:78:-146:0", total: 8.934370445317711}
      - {grasp: "S3:78:-146:180", total: 8.934370445317711}
      - {grasp: "S3:77:-148:0", total: 8.934557737266728}
      - {grasp: "S3:77:-148:180", total: 8.934557737266728}
      - {grasp: "S3:76:-147:0", total: 8.935211891496163}
      - {grasp: "S3:76:-147:180", total: 8.935211891496163}
      - {grasp: "S3:81:-149:180", total: 8.935454041152955}
      - {grasp: "S3:81:-149:0", total: 8.935454041152957}
      - {grasp: "S3:76:-148:0", total: 8.935811608316435}
      - {grasp: "S3:76:-148:180", total: 8.935811608316435}
      - {grasp: "S3:77:-146:0", total: 8.936249803655311}
      - {grasp: "S3:77:-146:180", total: 8.936249803655311}
      - {grasp: "S3:80:-149:0", total: 8.936263600832785}
      - {grasp: "S3:80:-149:180", total: 8.936263600832786}
      - {grasp: "S3:75:-147:0", total: 8.936830915945617}
      - {grasp: "S3:75:-147:180", total: 8.936830915945617}
      - {grasp: "S3:75:-148:0", total: 8.937101943466665}
      - {grasp: "S3:75:-148:180", total: 8.937101943466665}
      - {grasp: "S3:79:-149:180", total: 8.937106023402453}
      - {grasp: "S3:79:-149:0", total: 8.937106023402455}
      - {grasp: "S3:78:-149:180", total: 8.93798166019699}
      - {grasp: "S3:78:-149:0", total: 8.937981660196991}
      - {grasp: "S3:76:-146:0", total: 8.938168458192722}
      - {grasp: "S3:76:-146:180", total: 8.938168458192722}
      - {grasp: "S3:74:-148:0", total: 8.938429027965032}
      - {grasp: "S3:74:-148:180", total: 8.938429027965034}
      - {grasp: "S3:74:-147:0", total: 8.938488373139734}
      - {grasp: "S3:74:-147:180", total: 8.938488373139736}
      - {grasp: "S3:77:-149:0", total: 8.938890857692703}
      - {grasp: "S3:77:-149:180", total: 8.938890857692703}
