posebench_library(posebench_eval
  SRCS results.cc summary.cc
  DEPS posebench_core posebench_metrics posebench_loaders nlohmann_json::nlohmann_json)

posebench_test(eval_test
  SRCS results_test.cc summary_test.cc
  DEPS posebench_eval)
