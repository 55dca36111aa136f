# Two groups of sources, kept apart so that they can be worked on independently.
# MAT-file based: YCB-Video layout, meta.mat, PoseCNN / DenseFusion / VideoPose dumps.
set(POSEBENCH_LOADERS_MAT_SRCS
  box_file.cc densefusion_dump.cc frame_list.cc mat_file.cc point_set.cc posecnn_dump.cc
  videopose_dump.cc ycbv_dataset.cc ycbv_images.cc ycbv_meta.cc)
set(POSEBENCH_LOADERS_MAT_DEPS PkgConfig::MATIO posebench_opencv)
# JSON / CSV / mesh based: BOP layout, BOP19 CSV, meshes (assimp), data manifest.
set(POSEBENCH_LOADERS_BOP_SRCS)
set(POSEBENCH_LOADERS_BOP_DEPS)

posebench_library(posebench_loaders
  SRCS ${POSEBENCH_LOADERS_MAT_SRCS} ${POSEBENCH_LOADERS_BOP_SRCS}
  DEPS posebench_core ${POSEBENCH_LOADERS_MAT_DEPS} ${POSEBENCH_LOADERS_BOP_DEPS})

set(POSEBENCH_LOADERS_MAT_TESTS
  mat_file_test.cc ycbv_meta_test.cc)
set(POSEBENCH_LOADERS_BOP_TESTS)
if(POSEBENCH_LOADERS_MAT_TESTS OR POSEBENCH_LOADERS_BOP_TESTS)
  posebench_test(loaders_test
    SRCS ${POSEBENCH_LOADERS_MAT_TESTS} ${POSEBENCH_LOADERS_BOP_TESTS}
    DEPS posebench_loaders)
endif()
