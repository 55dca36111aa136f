# Fuzz targets (docs/reliability.md, "Fuzzing"). The target functions are a library that every
# build compiles: fuzz_regressions_test runs the committed inputs through them with a plain main
# (label unit, so the sanitizer stage runs it under ASan + UBSan too). POSEBENCH_FUZZ=ON (clang)
# adds the libFuzzer binary posebench_fuzz and one link fuzz_<target> to it per target.

# The target names, as in targets.cc (fuzz_regressions_test checks that the two lists agree).
set(POSEBENCH_FUZZ_TARGET_NAMES
  mat_any mat_meta mat_posecnn mat_densefusion mat_videopose mat_poserbpf
  points_xyz box_txt frame_list classes_txt bop_csv mesh
  bop_scene_gt bop_scene_camera bop_models_info bop_targets
  results_json gate_config safetensors depth_render)

posebench_library(posebench_fuzz_targets
  SRCS targets.cc
  DEPS posebench_loaders posebench_eval posebench_gate posebench_nets posebench_metrics)

posebench_test(fuzz_regressions_test
  SRCS regressions_test.cc
  DEPS posebench_fuzz_targets)
string(REPLACE ";" "," POSEBENCH_FUZZ_NAMES_CSV "${POSEBENCH_FUZZ_TARGET_NAMES}")
target_compile_definitions(fuzz_regressions_test PRIVATE
  POSEBENCH_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  POSEBENCH_FUZZ_CMAKE_NAMES="${POSEBENCH_FUZZ_NAMES_CSV}")

if(POSEBENCH_FUZZ)
  add_executable(posebench_fuzz fuzz_main.cc)
  target_compile_options(posebench_fuzz PRIVATE ${POSEBENCH_WARNINGS})
  target_link_libraries(posebench_fuzz PRIVATE posebench_fuzz_targets)
  target_link_options(posebench_fuzz PRIVATE -fsanitize=fuzzer)
  foreach(name IN LISTS POSEBENCH_FUZZ_TARGET_NAMES)
    add_custom_command(TARGET posebench_fuzz POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E create_symlink posebench_fuzz fuzz_${name}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} VERBATIM)
  endforeach()
endif()
