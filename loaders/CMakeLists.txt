posebench_library(posebench_loaders
  SRCS point_set.cc
  DEPS posebench_core)
