if(TARGET pipegrasp_kinematics)
  pipegrasp_add_test(kinematics_test
    SOURCES robot_test.cpp ik_test.cpp analytic_test.cpp bad_files_test.cpp ik_before_test.cpp
            ${PROJECT_SOURCE_DIR}/bench/reference/ik_before.cpp
    LIBS pipegrasp_kinematics)
  target_include_directories(kinematics_test PRIVATE ${PROJECT_SOURCE_DIR}/bench)
endif()
