# Predictors: the causal video predictor interface (predictor.h), the registry (one line per
# predictor) and each predictor in its own file.
posebench_library(posebench_baselines
  SRCS predictor.cc registry.cc dump_predictor.cc net_predictor.cc synthetic_features.cc
       videopose_transformer.cc
       convgru.cc
  DEPS posebench_eval posebench_nets posebench_loaders posebench_core posebench_opencv fmt::fmt)

posebench_test(baselines_test
  SRCS registry_test.cc
  DEPS posebench_baselines)
