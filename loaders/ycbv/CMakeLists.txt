# The YCB-Video layout: the dataset, -meta.mat ground truth, -box.txt files.
posebench_library(posebench_loaders_ycbv
  SRCS ycbv_dataset.cc ycbv_meta.cc box_file.cc
  DEPS posebench_loaders_dataset posebench_loaders_mat posebench_loaders_models posebench_core)
posebench_install_library(posebench_loaders_ycbv loaders_ycbv)
