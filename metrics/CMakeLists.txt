posebench_library(posebench_metrics
  SRCS auc.cc bop_errors.cc depth_render.cc depth_render_kernels.cc diameter.cc model_index.cc model_index_certified.cc
    model_index_queries.cc model_index_kernels.cc pose_errors.cc symmetry.cc vsd.cc vsd_kernels.cc
  DEPS posebench_core)
# No fused multiply-add contraction anywhere in the module, whatever CMAKE_CXX_FLAGS say
# (-march=native enables FMA): the kernels of every path, the brute-force references and the
# Eigen formulas they are tested against must round the same operations the same way.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(posebench_metrics PRIVATE -ffp-contract=off)
endif()
# sqrt without the errno branch (the values are the same: sqrt is correctly rounded either way).
set_source_files_properties(model_index_kernels.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# The AVX2 and AVX-512 kernels: their own translation units, compiled for their instruction
# sets and chosen at run time (metrics/model_index_kernels.h); with no contraction (above) they
# give the same bits as the portable SSE2 kernels.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(posebench_metrics PRIVATE model_index_kernels_avx2.cc
    model_index_kernels_avx512.cc depth_render_kernels_avx2.cc vsd_kernels_avx2.cc)
  set_source_files_properties(depth_render_kernels_avx2.cc vsd_kernels_avx2.cc PROPERTIES
    COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(depth_render_kernels.cc vsd_kernels.cc PROPERTIES
    COMPILE_DEFINITIONS "POSEBENCH_HAVE_AVX2_KERNELS")
  set_source_files_properties(model_index_kernels_avx2.cc PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(model_index_kernels_avx512.cc PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx2;-mfma")
  set_source_files_properties(model_index_kernels.cc PROPERTIES
    COMPILE_DEFINITIONS "POSEBENCH_HAVE_AVX2_KERNELS;POSEBENCH_HAVE_AVX512_KERNELS")
endif()

posebench_test(metrics_test
  SRCS adds_as_stored_test.cc adds_float32_test.cc auc_test.cc bop_errors_test.cc
    depth_render_test.cc depth_render_kernels_test.cc diameter_test.cc model_index_test.cc pose_errors_test.cc
    symmetry_test.cc vsd_kernels_test.cc vsd_test.cc
  DEPS posebench_metrics posebench_loaders nlohmann_json::nlohmann_json)
if(TARGET metrics_test)
  target_compile_definitions(metrics_test PRIVATE
    POSEBENCH_BOP19_DATA="${PROJECT_SOURCE_DIR}/tests/data/bop19")
endif()
# The ModelIndex tests once more with the portable kernels forced by the environment, and once
# with the kernels capped at AVX2 (where the CPU has AVX-512, the default runs those); the
# renderer's and VSD's tests too (their AVX2 face loop is the default where the CPU has it).
if(POSEBENCH_BUILD_TESTS)
  foreach(simd sse2 avx2)
    add_test(NAME metrics_test_simd_${simd} COMMAND metrics_test
      --gtest_filter=ModelIndex.*:DepthRender*:Vsd*)
    set_tests_properties(metrics_test_simd_${simd} PROPERTIES LABELS unit
      ENVIRONMENT "POSEBENCH_SIMD=${simd};POSEBENCH_DATA=${POSEBENCH_TEST_DATA}")
  endforeach()
endif()
posebench_install_library(posebench_metrics metrics)
