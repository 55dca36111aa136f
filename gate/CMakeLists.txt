posebench_library(posebench_gate
  SRCS gate.cc gate_bop19.cc gate_checks.cc gate_config.cc gate_conventions.cc gate_report.cc
    gate_significance.cc
  DEPS posebench_eval posebench_core nlohmann_json::nlohmann_json fmt::fmt)

posebench_test(gate_test
  SRCS gate_test.cc gate_bop19_test.cc gate_config_test.cc gate_conventions_test.cc
    gate_report_test.cc
  DEPS posebench_gate)
posebench_install_library(posebench_gate gate)
