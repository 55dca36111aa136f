posebench_library(posebench_metrics
  SRCS auc.cc diameter.cc model_index.cc pose_errors.cc symmetry.cc
  DEPS posebench_core posebench_nanoflann)

posebench_test(metrics_test
  SRCS auc_test.cc diameter_test.cc model_index_test.cc pose_errors_test.cc symmetry_test.cc
  DEPS posebench_metrics posebench_loaders)
