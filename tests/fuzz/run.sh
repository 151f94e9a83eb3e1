#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -O1, ASan + UBSan, into build-fuzz/) and runs each over its seed
# corpus in tests/fuzz/corpus/<target>/ with the libFuzzer flags given:
#   tests/fuzz/run.sh -runs=20000           what .ci/run does
#   tests/fuzz/run.sh -max_total_time=600   a longer campaign (bench/fuzz/run.sh SECONDS)
# Runs two targets at a time. Prints one line per target (runs, cov: edges, ft: features, corpus size), and exits non-zero when any target
# found a crash, a sanitizer report or an escaped exception; the input is kept as
# build-fuzz/findings/<target>-crash-* (reproduce: build-fuzz/tests/fuzz/fuzz_<target> FILE).
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -gt 0 ] || { echo "usage: $0 LIBFUZZER_FLAGS... (e.g. -runs=20000)" >&2; exit 2; }
targets=(scene layout_files measurement_csv model linktrack_stream linktrack_sidecar experiment_config recipe mcap)
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# -O1 without debug info: enough for the sanitizers, and the build is what CI waits for.
configure_log=$(mktemp)
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_C_FLAGS_RELEASE=-O1 -DUWB_FUZZ=ON -DUWB_BUILD_TESTS=OFF \
  -DUWB_BUILD_BENCH=OFF "${launcher[@]}" > "$configure_log" || { cat "$configure_log"; exit 1; }
rm -f "$configure_log"
cmake --build build-fuzz -j2 --target "${targets[@]/#/fuzz_}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p build-fuzz/findings

# One target: prints its line; returns 1 on a finding.
run_target() {
  local t=$1 work=build-fuzz/corpus/$1 log=build-fuzz/fuzz_$1.log last runs
  shift
  # New inputs go to build-fuzz/corpus/<target>/; the seeds in the repository are only read.
  mkdir -p "$work"
  if build-fuzz/tests/fuzz/fuzz_$t "$@" -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$t-" \
      "$work" "tests/fuzz/corpus/$t" > "$log" 2>&1; then
    last=$(grep -E '^#[0-9]+' "$log" | tail -1)
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz_$t: $runs runs,$(grep -oE ' cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' <<< "$last")"
  else
    echo "fuzz_$t: FOUND A PROBLEM (input in build-fuzz/findings/, log $log): $(grep -m1 -E 'finding:|ERROR:' "$log")"
    return 1
  fi
}
export -f run_target
# Two targets at a time (one per core), or $UWB_FUZZ_JOBS.
printf '%s\n' "${targets[@]}" | xargs -P "${UWB_FUZZ_JOBS:-2}" -I{} bash -c 'run_target "$@"' _ {} "$@"
