posebench_library(posebench_eval
  SRCS bootstrap.cc evaluate.cc merge.cc method_spec.cc results.cc shard.cc summary.cc
  DEPS posebench_core posebench_metrics posebench_loaders nlohmann_json::nlohmann_json)

posebench_test(eval_test
  SRCS bootstrap_test.cc evaluate_test.cc method_spec_test.cc results_test.cc shard_test.cc
    summary_test.cc
  DEPS posebench_eval
  TSAN)
posebench_install_library(posebench_eval eval)
