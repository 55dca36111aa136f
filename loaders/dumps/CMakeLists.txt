# Result dumps of other methods (ResultDump, result_dump.h): PoseCNN, DenseFusion, VideoPose and
# PoseRBPF .mat files and logs, BOP19 CSV.
posebench_library(posebench_loaders_dumps
  SRCS posecnn_dump.cc densefusion_dump.cc poserbpf_dump.cc videopose_dump.cc bop_csv_dump.cc
  DEPS posebench_loaders_mat posebench_core)
posebench_install_library(posebench_loaders_dumps loaders_dumps)
