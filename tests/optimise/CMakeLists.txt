pipegrasp_add_test(optimise_tests
  SOURCES random_test.cpp neighbourhood_test.cpp bees_test.cpp ga_pso_test.cpp run_test.cpp peers_test.cpp
          cutoff_test.cpp pareto_test.cpp str4_test.cpp exhaustive_test.cpp
  LIBS pipegrasp_optimise pipegrasp_peers Threads::Threads)
