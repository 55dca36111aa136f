# MAT files (MATLAB v5, what YCB-Video and its toolbox write): MatFile, the facade every MAT
# reader uses; posebench's MAT v5 reader (the only one: v7.3/HDF5 and v4 are refused); MatWriter.
posebench_library(posebench_loaders_mat
  SRCS mat_file.cc mat_v5_reader.cc mat_v5_strings.cc mat_writer.cc
  DEPS posebench_core fmt::fmt ZLIB::ZLIB)
posebench_install_library(posebench_loaders_mat loaders_mat)
