find_package(benchmark REQUIRED)

# One Google Benchmark executable per stage that has a <stage>_bench.cpp here.
foreach(stage frame kinematics collision fea evaluate)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}_bench.cpp AND TARGET pipegrasp_${stage})
    add_executable(${stage}_bench ${stage}_bench.cpp)
    target_link_libraries(${stage}_bench PRIVATE pipegrasp_${stage} benchmark::benchmark
                          pipegrasp_warnings)
    target_compile_definitions(${stage}_bench PRIVATE PIPEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

# The all-solutions IK as it was, timed beside today's (reference/ik_before.hpp).
if(TARGET kinematics_bench)
  target_sources(kinematics_bench PRIVATE reference/ik_before.cpp)
  target_include_directories(kinematics_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# The memo store is not a stage but gets the same kind of benchmark.
# It also measures the record encodings of pipeline/cache_keys.cpp, compiled in.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cache_bench.cpp AND TARGET pipegrasp_cache AND TARGET pipegrasp_evaluate)
  add_executable(cache_bench cache_bench.cpp ${PROJECT_SOURCE_DIR}/pipeline/cache_keys.cpp)
  target_include_directories(cache_bench PRIVATE ${PROJECT_SOURCE_DIR}/pipeline)
  target_link_libraries(cache_bench PRIVATE pipegrasp_cache pipegrasp_parse pipegrasp_kinematics
                        pipegrasp_collision pipegrasp_fea pipegrasp_evaluate benchmark::benchmark
                        pipegrasp_warnings)
endif()

# The fixed cost of an order in `run` and `batch` (loading, building the models, the context
# key), from the pipeline's shared code.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/order_bench.cpp AND TARGET pipegrasp_pipeline)
  add_executable(order_bench order_bench.cpp)
  target_link_libraries(order_bench PRIVATE pipegrasp_pipeline benchmark::benchmark pipegrasp_warnings)
  target_compile_definitions(order_bench PRIVATE PIPEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
