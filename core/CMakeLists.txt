posebench_library(posebench_core
  SRCS atomic_file.cc camera.cc error.cc frame.cc object_classes.cc parallel.cc progress.cc rigid3.cc test_data.cc text.cc
  DEPS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX)

posebench_test(core_test
  SRCS frame_test.cc parallel_test.cc rigid3_test.cc object_classes_test.cc text_test.cc atomic_file_test.cc
  DEPS posebench_core)
