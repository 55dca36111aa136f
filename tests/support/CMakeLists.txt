# The testing library (docs/architecture.md, "Test helpers"): everything tests and benchmarks
# share, and nothing production code links. Three targets, layered so that a unit test links only
# what it tests (the sanitizer builds build nothing more):
#   posebench_testing            data locations ($POSEBENCH_DATA, $POSEBENCH_FIXTURES, the
#                                process's temporary folder), the CLI runner of the end-to-end
#                                tests, header-only matchers (InputError, MAT bytes, gate inputs, JSON files);
#                                every posebench_test and posebench_bench links it
#   posebench_testing_reports    results files and golden files of the report tests
#   posebench_testing_baselines  the synthetic dataset and dumps of the predictor tests
posebench_library(posebench_testing
  SRCS test_data.cc cli_runner_testing.cc
  DEPS posebench_core GTest::gtest fmt::fmt)
# Defaults for tests and benchmarks run from any folder ($POSEBENCH_DATA / $POSEBENCH_FIXTURES /
# $POSEBENCH_BIN override them).
set_source_files_properties(test_data.cc PROPERTIES COMPILE_DEFINITIONS
  "POSEBENCH_DEFAULT_DATA=\"${POSEBENCH_TEST_DATA}\";POSEBENCH_DEFAULT_FIXTURES=\"${POSEBENCH_TEST_FIXTURES}\"")
target_compile_definitions(posebench_testing PRIVATE
  POSEBENCH_DEFAULT_BIN="$<TARGET_FILE:posebench>")

if(POSEBENCH_BUILD_TESTS)
  posebench_library(posebench_testing_reports SRCS report_testing.cc
    DEPS posebench_testing posebench_eval fmt::fmt)
  target_compile_definitions(posebench_testing_reports
    PUBLIC POSEBENCH_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden")
  posebench_library(posebench_testing_baselines SRCS baselines_testing.cc
    DEPS posebench_testing posebench_baselines posebench_synth posebench_synth_heads)
endif()
