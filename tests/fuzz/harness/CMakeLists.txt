# libFuzzer harnesses of the three loaders, built by clang in the sub-build that
# tests/fuzz/run_fuzzers.sh configures (PIPEGRASP_BUILD_FUZZERS=ON, every target compiled with
# -fsanitize=fuzzer-no-link,address,undefined); only the harnesses link libFuzzer itself.
foreach(loader order robot cell)
  add_executable(fuzz_${loader} fuzz_${loader}.cpp)
  target_compile_definitions(fuzz_${loader} PRIVATE PIPEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${loader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${loader} PRIVATE pipegrasp_warnings)
endforeach()
target_link_libraries(fuzz_order PRIVATE pipegrasp_parse)
target_link_libraries(fuzz_robot PRIVATE pipegrasp_kinematics)
# The cell loader alone: the collision model (most of pipegrasp_collision's compile time) is not
# what reads the file.
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
target_sources(fuzz_cell PRIVATE ${PROJECT_SOURCE_DIR}/stages/collision/cell.cpp)
target_link_libraries(fuzz_cell PRIVATE pipegrasp_frame pipegrasp_core fcl assimp::assimp)
