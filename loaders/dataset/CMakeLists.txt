# The Dataset interface (dataset.h) both layouts implement, and frame lists.
posebench_library(posebench_loaders_dataset
  SRCS frame_list.cc
  DEPS posebench_core Eigen3::Eigen)
posebench_install_library(posebench_loaders_dataset loaders_dataset)
