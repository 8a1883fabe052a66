pipegrasp_add_test(cli_tests SOURCES validate_test.cpp run_test.cpp export_test.cpp bench_paper_test.cpp LIBS pipegrasp_core pipegrasp_export nlohmann_json::nlohmann_json)
add_dependencies(cli_tests pipegrasp)
# The nightly-scale benchmark's generator (bench/nightly/nightly_bench.py): every order it
# writes is a valid order that `validate` accepts with everything it references.
add_test(NAME bench.nightly_generator
         COMMAND sh -c "python3 '${PROJECT_SOURCE_DIR}/bench/nightly/nightly_bench.py' --generate-only \"$0\" --orders 12 --certified-every 4 && '$<TARGET_FILE:pipegrasp>' validate --root \"$0\" \"$0\"/bench/*.yaml"
                 ${CMAKE_CURRENT_BINARY_DIR}/nightly-generator)
# The version the programs' headers name.
target_compile_definitions(cli_tests PRIVATE PIPEGRASP_TEST_VERSION="${PROJECT_VERSION}")
