# MAT files (MATLAB v5, what YCB-Video and its toolbox write): MatFile, the facade every MAT
# reader uses; the in-house v5 reader; matio for the rest; MatWriter.
posebench_library(posebench_loaders_mat
  SRCS mat_file.cc mat_v5_reader.cc mat_v5_strings.cc
  DEPS posebench_core PkgConfig::MATIO ZLIB::ZLIB)
posebench_install_library(posebench_loaders_mat loaders_mat)
