#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the order, robot and cell loaders with clang in a
# sub-build and runs each for SECONDS seconds from the committed seed corpus
# (tests/fuzz/corpus/<loader>/). Any crash, hang (> 10 s on one input), memory blow-up
# (> 2.5 GB) or sanitizer report fails it, leaving the input in BUILD/artifacts/.
#   tests/fuzz/run_fuzzers.sh SOURCE_DIR BUILD_DIR SECONDS [LOADER...]
# Exit status 77 (CTest's skip) only where clang cannot build a fuzzer at all, saying why.
set -euo pipefail
source_dir=$1 build_dir=$2 seconds=$3
shift 3
loaders=("$@")
[ ${#loaders[@]} -gt 0 ] || loaders=(order robot cell)

mkdir -p "$build_dir"
if ! command -v clang++ >/dev/null 2>&1; then
  echo "SKIP: clang++ is not installed (scripts/setup.sh installs clang and libclang-rt-14-dev)"
  exit 77
fi
probe="$build_dir/probe.cpp"
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' >"$probe"
if ! clang++ -fsanitize=fuzzer,address,undefined "$probe" -o "$build_dir/probe" 2>"$build_dir/probe.log"; then
  echo "SKIP: clang++ cannot link -fsanitize=fuzzer,address,undefined (libclang-rt-14-dev missing?):"
  cat "$build_dir/probe.log"
  exit 77
fi

cmake -S "$source_dir" -B "$build_dir/build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" -DPIPEGRASP_SANITIZE=fuzzer-no-link,address,undefined \
  -DPIPEGRASP_BUILD_FUZZERS=ON -DPIPEGRASP_BUILD_TESTS=OFF -DPIPEGRASP_BUILD_BENCH=OFF \
  -DPIPEGRASP_WERROR=OFF >"$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
targets=()
for loader in "${loaders[@]}"; do targets+=("fuzz_$loader"); done
cmake --build "$build_dir/build" -j2 --target "${targets[@]}" >"$build_dir/build.log" 2>&1 ||
  { tail -50 "$build_dir/build.log"; exit 1; }

export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1
status=0
for loader in "${loaders[@]}"; do
  corpus="$build_dir/corpus/$loader"
  mkdir -p "$corpus" "$build_dir/artifacts"
  log="$build_dir/fuzz_$loader.log"
  if "$build_dir/build/tests/fuzz/harness/fuzz_$loader" "$corpus" "$source_dir/tests/fuzz/corpus/$loader" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$build_dir/artifacts/$loader-" >"$log" 2>&1; then
    echo "fuzz_$loader: clean: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') inputs in ${seconds} s"
  else
    echo "fuzz_$loader: FAILED (input in $build_dir/artifacts/):"
    tail -60 "$log"
    status=1
  fi
done
exit $status
