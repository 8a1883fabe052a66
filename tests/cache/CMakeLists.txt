# The writer is a separate process on purpose: the kill -9 and multi-process tests need real
# processes sharing one cache file, not threads.
add_executable(cache_test_writer writer.cpp)
target_link_libraries(cache_test_writer PRIVATE pipegrasp_cache pipegrasp_warnings)

pipegrasp_add_test(cache_tests
  SOURCES content_hash_test.cpp memo_store_test.cpp memo_store_fault_test.cpp
          memo_store_merge_test.cpp
  LIBS pipegrasp_cache)
target_compile_definitions(cache_tests PRIVATE
  CACHE_TEST_WRITER="$<TARGET_FILE:cache_test_writer>")
add_dependencies(cache_tests cache_test_writer)
# The tests look at the file with SQLite and check digests against xxhash directly.
find_package(SQLite3 REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(cache_tests PRIVATE SQLite::SQLite3 PkgConfig::XXHASH)

# The `pipegrasp cache` command, run as a user would. Needs the whole CLI built.
if(TARGET pipegrasp)
  pipegrasp_add_test(cache_cli_tests SOURCES cache_cli_test.cpp LIBS pipegrasp_cache
                     nlohmann_json::nlohmann_json)
  add_dependencies(cache_cli_tests pipegrasp)
endif()
