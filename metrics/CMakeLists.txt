posebench_library(posebench_metrics
  SRCS auc.cc diameter.cc model_index.cc model_index_kernels.cc pose_errors.cc symmetry.cc
  DEPS posebench_core posebench_nanoflann)
# sqrt without the errno branch, so MeanNearestDistance's roots vectorise (the values are the
# same: sqrt is correctly rounded either way).
set_source_files_properties(model_index.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# The AVX2 kernels: their own translation unit, compiled for AVX2/FMA and chosen at run time
# (metrics/model_index_kernels.h); no fused multiply-add contraction, so they give the same
# bits as the portable SSE2 kernels.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(posebench_metrics PRIVATE model_index_kernels_avx2.cc)
  set_source_files_properties(model_index_kernels_avx2.cc PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
  set_source_files_properties(model_index_kernels.cc PROPERTIES
    COMPILE_DEFINITIONS POSEBENCH_HAVE_AVX2_KERNELS)
endif()

posebench_test(metrics_test
  SRCS adds_as_stored_test.cc auc_test.cc diameter_test.cc model_index_test.cc pose_errors_test.cc
    symmetry_test.cc
  DEPS posebench_metrics posebench_loaders)
# The ModelIndex tests once more with the portable kernels forced by the environment.
if(POSEBENCH_BUILD_TESTS)
  add_test(NAME metrics_test_simd_sse2 COMMAND metrics_test --gtest_filter=ModelIndex.*)
  set_tests_properties(metrics_test_simd_sse2 PROPERTIES LABELS unit
    ENVIRONMENT "POSEBENCH_SIMD=sse2;POSEBENCH_DATA=${POSEBENCH_TEST_DATA}")
endif()
posebench_install_library(posebench_metrics metrics)
