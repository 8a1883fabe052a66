find_package(GTest REQUIRED)
include(GoogleTest)

# pipegrasp_add_test(NAME SOURCES... LIBS ... [ONE_PROCESS CTEST_NAME]): one GoogleTest
# executable, its tests in CTest; with ONE_PROCESS all of them as the one CTest test CTEST_NAME,
# for suites whose set-up is costly and shared (each discovered test is a process of its own).
function(pipegrasp_add_test name)
  cmake_parse_arguments(ARG "" "ONE_PROCESS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main pipegrasp_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE PIPEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             PIPEGRASP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(ARG_ONE_PROCESS)
    add_test(NAME ${ARG_ONE_PROCESS} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

foreach(dir layout core frame parse schema kinematics collision fea evaluate optimise export cache cli batch fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
