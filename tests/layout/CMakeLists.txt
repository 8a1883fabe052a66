# The layering, read off the #include lines: no stage includes pipeline/ or cache/, and no
# cycles between stages or between files.
add_test(NAME layout.includes_flow_one_way_without_cycles
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
