add_library(pipegrasp_optimise STATIC optimiser.cpp run.cpp neighbourhood.cpp bees.cpp ga.cpp pso.cpp exhaustive.cpp pareto.cpp)
target_link_libraries(pipegrasp_optimise
  PUBLIC pipegrasp_evaluate pipegrasp_frame pipegrasp_parse
  PRIVATE pipegrasp_warnings)

# pagmo2 supplies the peer algorithms the paper's optimisers are benchmarked against (peers.hpp);
# a library of its own so that only the benchmark links it.
find_package(Pagmo REQUIRED)
add_library(pipegrasp_peers STATIC peers.cpp)
target_link_libraries(pipegrasp_peers PUBLIC pipegrasp_optimise PRIVATE pipegrasp_warnings Pagmo::pagmo)
