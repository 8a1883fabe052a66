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

# Every third-party dependency is a Debian package; nothing is fetched at build time.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_library(pipegrasp_warnings INTERFACE)
target_compile_options(pipegrasp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wimplicit-fallthrough
                       # GCC 12 reports std::string concatenation falsely (GCC bug 105329).
                       -Wno-restrict)
if(PIPEGRASP_WERROR)
  target_compile_options(pipegrasp_warnings INTERFACE -Werror)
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
