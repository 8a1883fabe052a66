if(TARGET pipegrasp_kinematics)
  pipegrasp_add_test(kinematics_test
    SOURCES robot_test.cpp ik_test.cpp analytic_test.cpp bad_files_test.cpp
    LIBS pipegrasp_kinematics)
endif()
