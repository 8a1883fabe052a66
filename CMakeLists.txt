cmake_minimum_required(VERSION 3.22)
project(pipegrasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PIPEGRASP_WERROR "Treat compiler warnings as errors" ON)
option(PIPEGRASP_BUILD_TESTS "Build the test suite" ON)
option(PIPEGRASP_BUILD_BENCH "Build the micro-benchmarks" ON)
option(PIPEGRASP_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; see tests/fuzz/)" OFF)
# Sanitizers for every target, as for -fsanitize=: "address,undefined" for the test suite
# (scripts/sanitize.sh), "fuzzer-no-link,address,undefined" for the fuzzing build. Empty: none.
set(PIPEGRASP_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=...), e.g. address,undefined")
if(PIPEGRASP_SANITIZE)
  # Every finding stops the program (UBSan would print and go on), so a test cannot pass over one.
  add_compile_options(-fsanitize=${PIPEGRASP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${PIPEGRASP_SANITIZE})
endif()

# Every third-party dependency is a Debian package; nothing is fetched at build time.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_library(pipegrasp_warnings INTERFACE)
target_compile_options(pipegrasp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wimplicit-fallthrough)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports std::string concatenation falsely (GCC bug 105329).
  target_compile_options(pipegrasp_warnings INTERFACE -Wno-restrict)
endif()
if(PIPEGRASP_WERROR)
  target_compile_options(pipegrasp_warnings INTERFACE -Werror)
endif()
if(PIPEGRASP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 under -fsanitize reports a maybe-uninitialized value inside <regex> that is not.
  target_compile_options(pipegrasp_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

# stages/ is the include root of every stage library (#include "frame/pipe_frame.hpp").
# pipeline/ is deliberately not on a stage's include path: stages never see the CLI.
add_subdirectory(schemas)
add_subdirectory(stages)
add_subdirectory(cache)
add_subdirectory(pipeline)
add_subdirectory(bench/paper)

if(PIPEGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PIPEGRASP_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(PIPEGRASP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz/harness)
endif()
