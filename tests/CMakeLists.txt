# Shared by the end-to-end tests: runs the posebench binary ($POSEBENCH_BIN, set by CTest).
posebench_library(posebench_test_support SRCS cli_runner.cc DEPS GTest::gtest fmt::fmt)
target_compile_definitions(posebench_test_support PRIVATE
  POSEBENCH_DEFAULT_BIN="$<TARGET_FILE:posebench>")

posebench_test(evaluate_e2e_test
  SRCS evaluate_e2e_test.cc
  DEPS posebench_test_support posebench_eval
  LABELS e2e)
add_dependencies(evaluate_e2e_test posebench)

posebench_test(gate_e2e_test
  SRCS gate_e2e_test.cc
  DEPS posebench_test_support posebench_eval nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(gate_e2e_test posebench)
