# The BOP layout: scene_gt.json / scene_camera.json / models_info.json / test_targets_bop19.json.
posebench_library(posebench_loaders_bop
  SRCS bop_dataset.cc bop_dataset_params.cc bop_json.cc bop_targets.cc
  DEPS posebench_loaders_dataset posebench_loaders_models posebench_core
    nlohmann_json::nlohmann_json)
posebench_install_library(posebench_loaders_bop loaders_bop)
