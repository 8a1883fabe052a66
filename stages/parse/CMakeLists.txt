add_library(pipegrasp_parse STATIC order.cpp ahp.cpp)
target_link_libraries(pipegrasp_parse PUBLIC pipegrasp_frame pipegrasp_core PRIVATE pipegrasp_warnings)
