add_executable(schema_check schema_check.cpp)
target_link_libraries(schema_check PRIVATE pipegrasp_core pipegrasp_warnings)
# Debian's interpreter: python3-jsonschema and python3-yaml are installed for it by setup.sh.
add_test(NAME schema.loader_agrees_with_jsonschema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck.py
                 $<TARGET_FILE:schema_check> ${PROJECT_SOURCE_DIR})
