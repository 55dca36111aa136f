posebench_library(posebench_eval
  SRCS evaluate.cc method_spec.cc results.cc summary.cc
  DEPS posebench_core posebench_metrics posebench_loaders nlohmann_json::nlohmann_json)

posebench_test(eval_test
  SRCS evaluate_test.cc method_spec_test.cc results_test.cc summary_test.cc
  DEPS posebench_eval)
posebench_install_library(posebench_eval eval)
