# Network heads over dumped backbone features: safetensors, float32 kernels, the VideoPose
# transformer head, the ConvGRU baseline, the feature dump and its windows.
posebench_library(posebench_nets
  SRCS safetensors.cc kernels.cc kernels_avx2.cc ops.cc regressor.cc videopose_transformer.cc
       convgru.cc feature_dump.cc windows.cc temporal_head.cc
  DEPS posebench_core nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

# Only this translation unit is compiled for AVX2+FMA; nets::Gemm calls it only after
# __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") (kernels.cc).
set_source_files_properties(kernels_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")

posebench_test(nets_test
  SRCS safetensors_test.cc kernels_test.cc fixture_test.cc windows_test.cc
       videopose_transformer_test.cc
  DEPS posebench_nets posebench_synth_heads)

# The fixture cases once more with the portable path forced through the environment.
if(POSEBENCH_BUILD_TESTS)
  add_test(NAME nets_fixtures_env_sse2 COMMAND nets_test --gtest_filter=NetsFixture*:SimdEnv*)
  set_tests_properties(nets_fixtures_env_sse2 PROPERTIES LABELS unit
    ENVIRONMENT "POSEBENCH_SIMD=sse2;POSEBENCH_EXPECT_SIMD=sse2")
endif()
posebench_install_library(posebench_nets nets)
