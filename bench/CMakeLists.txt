# Google Benchmark programs (see docs/performance.md for how to run them and the numbers).
posebench_bench(adds_bench
  SRCS adds_bench.cc
  DEPS posebench_metrics posebench_loaders posebench_core posebench_nanoflann OpenMP::OpenMP_CXX fmt::fmt)

posebench_bench(evaluate_bench
  SRCS evaluate_bench.cc
  DEPS posebench_eval posebench_loaders fmt::fmt)

posebench_bench(nets_bench
  SRCS nets_bench.cc
  DEPS posebench_nets fmt::fmt)
