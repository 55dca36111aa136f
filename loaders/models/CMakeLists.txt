# Object models: point sets (points.xyz) and meshes (PLY/OBJ through assimp, with checks).
posebench_library(posebench_loaders_models
  SRCS point_set.cc mesh.cc mesh_check.cc
  DEPS posebench_core assimp::assimp Eigen3::Eigen)
posebench_install_library(posebench_loaders_models loaders_models)
