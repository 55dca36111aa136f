# Predictors: the causal video predictor interface (predictor.h), the registry (one line per
# predictor) and each predictor in its own file.
posebench_library(posebench_baselines
  SRCS dump_predictor.cc predictor.cc registry.cc run.cc run_inputs.cc temporal_fusion.cc
    temporal_smoother.cc ablate.cc
  DEPS posebench_eval posebench_loaders posebench_core posebench_opencv fmt::fmt
    nlohmann_json::nlohmann_json)

posebench_test(baselines_test
  SRCS registry_test.cc
  DEPS posebench_baselines)
