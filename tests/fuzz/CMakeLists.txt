# The loaders under libFuzzer for a bounded time: the harnesses are built by clang in a
# sub-build of their own (GCC cannot link libFuzzer), then each runs for
# PIPEGRASP_FUZZ_SECONDS from the committed seed corpus. Skipped, saying why, only where clang
# cannot build a fuzzer.
set(PIPEGRASP_FUZZ_SECONDS 20 CACHE STRING "Seconds each loader is fuzzed by the fuzz.loaders test")
if(NOT PIPEGRASP_SANITIZE)
  add_test(NAME fuzz.loaders
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/fuzz ${PIPEGRASP_FUZZ_SECONDS})
  # The longest test: a high cost makes CTest start it first, beside the others.
  set_tests_properties(fuzz.loaders PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800 COST 10000)
endif()
