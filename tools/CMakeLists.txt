# Option helpers of the commands (choices with suggestions, Check() errors under flag names).
posebench_library(posebench_cli_flags SRCS flags.cc DEPS posebench_core CLI11::CLI11 fmt::fmt)
posebench_test(cli_flags_test SRCS flags_test.cc DEPS posebench_cli_flags)

add_executable(posebench
  main.cc
  cmd_compare.cc cmd_demo.cc cmd_evaluate.cc cmd_gate.cc cmd_merge.cc cmd_plot.cc cmd_report.cc
  cmd_synth.cc cmd_table.cc cmd_verify.cc cmd_visualize.cc
  cmd_ablate.cc cmd_predict.cc cmd_predictors.cc predict_run.cc demo_heads.cc
  cmd_features.cc)
target_compile_options(posebench PRIVATE ${POSEBENCH_WARNINGS})
target_link_libraries(posebench PRIVATE posebench_eval posebench_loaders
  posebench_metrics posebench_core posebench_cli_flags CLI11::CLI11 fmt::fmt)
target_link_libraries(posebench PRIVATE posebench_gate)
target_link_libraries(posebench PRIVATE posebench_synth posebench_synth_heads)
target_link_libraries(posebench PRIVATE posebench_reports)
target_link_libraries(posebench PRIVATE posebench_baselines)
target_link_libraries(posebench PRIVATE posebench_features)
posebench_architecture_target(posebench)
install(TARGETS posebench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
