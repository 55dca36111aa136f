# loaders/: one sub-folder per concept, each a library with its dependencies written out
# (docs/architecture.md). posebench_loaders is the entry point: OpenDataset (open_dataset.h) over
# both layouts, and every reader except the images (posebench_loaders_images, the only one that
# needs OpenCV: commands that read no image never load it).
add_subdirectory(mat)
add_subdirectory(dataset)
add_subdirectory(models)
add_subdirectory(ycbv)
add_subdirectory(bop)
add_subdirectory(dumps)
add_subdirectory(images)

posebench_library(posebench_loaders
  SRCS open_dataset.cc
  DEPS posebench_loaders_ycbv posebench_loaders_bop posebench_loaders_dumps
    posebench_loaders_models posebench_loaders_mat posebench_loaders_dataset posebench_core
    fmt::fmt)
posebench_install_library(posebench_loaders loaders)

# One test binary for the whole module: the tests sit beside the code in the sub-folders;
# hostile_inputs_test.cc, across them, here.
posebench_test(loaders_test
  SRCS mat/mat_file_test.cc mat/mat_writer_test.cc
    models/point_set_test.cc models/mesh_test.cc
    ycbv/ycbv_dataset_test.cc ycbv/ycbv_meta_test.cc ycbv/ycbv_camera_pose_test.cc
    images/ycbv_images_test.cc images/bop_images_test.cc
    bop/bop_dataset_test.cc bop/bop_dataset_params_test.cc
    dumps/bop_csv_dump_test.cc dumps/densefusion_dump_test.cc dumps/posecnn_dump_test.cc
    dumps/poserbpf_dump_test.cc dumps/videopose_dump_test.cc
    hostile_inputs_test.cc
  DEPS posebench_loaders posebench_loaders_images)
