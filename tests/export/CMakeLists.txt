if(TARGET pipegrasp_export)
  pipegrasp_add_test(export_test
    SOURCES motion_test.cpp program_test.cpp readers_test.cpp readers.cpp report_test.cpp
    LIBS pipegrasp_export yaml-cpp)
endif()
