#!/usr/bin/env bash
# Builds pipegrasp and its whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (GCC, -fsanitize=address,undefined, every finding fatal) in build-sanitize/ and runs the suite.
#   scripts/sanitize.sh [ctest arguments...]
# The allocation-counting FEA test replaces malloc and is left out of this build; the fuzzing
# test runs in the normal build. Leak checking is on.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-sanitize
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIPEGRASP_SANITIZE=address,undefined \
  -DPIPEGRASP_BUILD_BENCH=OFF
cmake --build "$build" -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The command-line tests bound each run with `timeout`; sanitized code runs several times slower.
export PIPEGRASP_TEST_TIME_SCALE=4
ctest --test-dir "$build" --output-on-failure -j2 "$@"
