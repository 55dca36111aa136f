#!/usr/bin/env bash
# Reproduces every table of docs/performance.md: builds the benchmark programs in build-bench/
# (Release, no -march: the default Debian x86-64 target, AVX2 chosen at run time) and runs them,
# each output saved under $OUT (default perf-results/) with the machine's load before and after.
# Run from the repository root on an idle machine; real data from $POSEBENCH_DATA (default
# ../shared/data). Takes about 10 minutes on 2 cores (the evaluation stand-in dataset is written
# once to $TMPDIR, about 2 minutes more on the first run).
#
# Usage: bench/run_performance.sh [--quick]   (--quick: 1 repetition instead of 3, no 1M points)
set -euo pipefail
reps=3
scaling_filter=""
if [[ "${1:-}" == "--quick" ]]; then
  reps=1
  scaling_filter="--max_points=100000"
fi
out="${OUT:-perf-results}"
mkdir -p "$out"
export POSEBENCH_DATA="${POSEBENCH_DATA:-../shared/data}"
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DPOSEBENCH_BUILD_BENCH=ON \
  -DPOSEBENCH_BUILD_TESTS=OFF > "$out/cmake.log"
cmake --build build-bench -j"$(nproc)" --target adds_bench evaluate_bench adds_scaling_bench \
  > "$out/build.log"

run() {  # run NAME COMMAND...: output to $out/NAME.txt, with the load before and after
  local name="$1"
  shift
  {
    echo "# $*"
    echo "# $(date -u +%FT%TZ) $(uname -m) $(nproc) CPUs: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
    echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)"
    "$@"
    echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
  } 2>&1 | tee "$out/$name.txt"
}

# ADD-S on the 21 real models: (a) static index, AVX2 and SSE2 kernels, vs (b) rebuilt tree,
# (c) brute force, threads, leaf sizes.
run adds ./build-bench/bench/adds_bench --benchmark_repetitions=$reps \
  --benchmark_report_aggregates_only=true
# The same with the portable kernels forced (the SSE2 column of the tables).
run adds_sse2 env POSEBENCH_SIMD=sse2 ./build-bench/bench/adds_bench \
  --benchmark_filter='a_static_index/|b_rebuilt' --benchmark_repetitions=$reps \
  --benchmark_report_aggregates_only=true
# Model size 1k..1M points, and FLANN (exact single tree, default approximate search).
run adds_scaling ./build-bench/bench/adds_scaling_bench $scaling_filter
# The 2949 keyframes: evaluate at 1 and 2 threads, loading alone at 1 and 2 threads.
run evaluate ./build-bench/bench/evaluate_bench --benchmark_repetitions=$reps \
  --benchmark_report_aggregates_only=true
run evaluate_sse2 env POSEBENCH_SIMD=sse2 ./build-bench/bench/evaluate_bench \
  --benchmark_filter=Evaluate --benchmark_repetitions=$reps \
  --benchmark_report_aggregates_only=true
echo "results in $out/"
