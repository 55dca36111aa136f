# MAT files (MATLAB v5, what YCB-Video and its toolbox write), one concept a file: MatFile, the
# facade every MAT reader uses (mat_file); posebench's MAT v5 reader, the only one: v7.3/HDF5 and
# v4 are refused (mat_v5_reader, mat_v5_strings); MatWriter (mat_writer); the format's
# vocabulary they share (mat_v5_format).
posebench_library(posebench_loaders_mat
  SRCS mat_file.cc mat_v5_format.cc mat_v5_reader.cc mat_v5_strings.cc mat_writer.cc
  DEPS posebench_core fmt::fmt ZLIB::ZLIB)
posebench_install_library(posebench_loaders_mat loaders_mat)
