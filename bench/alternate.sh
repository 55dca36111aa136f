#!/usr/bin/env bash
# Compares two builds of one Google Benchmark program on a machine whose speed drifts: runs them
# alternately, ROUNDS rounds of 5 repetitions each, and prints per benchmark the minimum and
# the mean real time of each binary (docs/performance.md, "Fourth pass on issue 12").
#
# Usage: bench/alternate.sh BINARY_A BINARY_B ROUNDS FILTER
#   e.g. bench/alternate.sh /tmp/adds_before build/bench/adds_bench 3 'a_static_index/'
set -euo pipefail
if [[ $# -ne 4 ]]; then
  echo "usage: bench/alternate.sh BINARY_A BINARY_B ROUNDS FILTER" >&2
  exit 2
fi
a="$1" b="$2" rounds="$3" filter="$4"
for bin in "$a" "$b"; do
  [[ -x "$bin" ]] || { echo "bench/alternate.sh: $bin: not an executable file" >&2; exit 2; }
done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench/alternate.sh: ROUNDS: expected a positive integer, got '$rounds'" >&2; exit 2; }
echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 0; r < rounds; ++r)); do
  for bin in "$a" "$b"; do
    "$bin" --benchmark_filter="$filter" --benchmark_repetitions=5 \
        --benchmark_report_aggregates_only=false 2>/dev/null |
      awk -v bin="$bin" '$1 ~ /^[A-Za-z]/ && $1 !~ /_(mean|median|stddev|cv)$/ && $3 ~ /^(ns|us|ms|s)$/ {
        print bin, $1, $2, $3 }'
  done
done | awk '{ key = $1 " " $2; if (!(key in lo) || $3 < lo[key]) lo[key] = $3; sum[key] += $3;
              n[key]++; unit[key] = $4 }
            END { for (k in lo) printf "%s  min %.3g %s  mean %.3g %s  (%d runs)\n", k, lo[k],
                  unit[k], sum[k] / n[k], unit[k], n[k] }' | sort -k2,2 -k1,1
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
