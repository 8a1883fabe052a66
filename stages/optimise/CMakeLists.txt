add_library(pipegrasp_optimise STATIC optimiser.cpp neighbourhood.cpp bees.cpp ga.cpp pso.cpp exhaustive.cpp)
target_link_libraries(pipegrasp_optimise
  PUBLIC pipegrasp_evaluate pipegrasp_frame pipegrasp_parse
  PRIVATE pipegrasp_warnings)
