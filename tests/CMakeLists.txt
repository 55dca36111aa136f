# The end-to-end tests run the posebench binary ($POSEBENCH_BIN, set by CTest) through the
# testing library (tests/support/, posebench_testing, which every posebench_test links).

posebench_test(evaluate_e2e_test
  SRCS evaluate_e2e_test.cc
  DEPS posebench_testing posebench_eval
  LABELS e2e)
add_dependencies(evaluate_e2e_test posebench)

# Issue 9 item 8: rotations used as stored, on the real rounded ground truth (shared data).
posebench_test(rotations_as_stored_test
  SRCS rotations_as_stored_test.cc
  DEPS posebench_eval fmt::fmt)

posebench_test(evaluate_dumps_e2e_test
  SRCS evaluate_dumps_e2e_test.cc
  DEPS posebench_testing posebench_eval
  LABELS e2e)
add_dependencies(evaluate_dumps_e2e_test posebench)

posebench_test(verify_frames_e2e_test
  SRCS verify_frames_e2e_test.cc
  DEPS posebench_testing posebench_loaders
  LABELS e2e)
add_dependencies(verify_frames_e2e_test posebench)

posebench_test(gate_e2e_test
  SRCS gate_e2e_test.cc
  DEPS posebench_testing posebench_eval nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(gate_e2e_test posebench)

# evaluate --metrics bop19, table --kind bop, gate --bop-max-drop (docs/evaluate.md).
posebench_test(bop19_e2e_test
  SRCS bop19_e2e_test.cc
  DEPS posebench_testing nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(bop19_e2e_test posebench)
if(TARGET bop19_e2e_test)
  target_compile_definitions(bop19_e2e_test PRIVATE
    POSEBENCH_BOP19_DATA="${PROJECT_SOURCE_DIR}/tests/data/bop19")
endif()

# VSD in `evaluate --metrics bop19` on the BOP files of `synth --bop` (docs/evaluate.md).
posebench_test(bop19_vsd_e2e_test
  SRCS bop19_vsd_e2e_test.cc
  DEPS posebench_testing posebench_loaders_images posebench_loaders_models posebench_metrics
    nlohmann_json::nlohmann_json fmt::fmt
  LABELS e2e)
add_dependencies(bop19_vsd_e2e_test posebench)
if(TARGET bop19_vsd_e2e_test)
  target_compile_definitions(bop19_vsd_e2e_test PRIVATE
    POSEBENCH_BOP19_DATA="${PROJECT_SOURCE_DIR}/tests/data/bop19")
endif()

# evaluate --metrics bop19 on other BOP datasets' layouts (synth --bop-dataset: tless, itodd,
# lmo) against bop_toolkit's scoring with dataset_params.py (docs/formats-bop.md).
posebench_test(bop19_datasets_e2e_test
  SRCS bop19_datasets_e2e_test.cc
  DEPS posebench_testing nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(bop19_datasets_e2e_test posebench)
if(TARGET bop19_datasets_e2e_test)
  target_compile_definitions(bop19_datasets_e2e_test PRIVATE
    POSEBENCH_BOP19_DATA="${PROJECT_SOURCE_DIR}/tests/data/bop19")
endif()

# Reports (docs/reports.md): tables, compare, plots and the HTML report, end to end.
foreach(report_test report_table_test report_plot_test report_browser_test
    report_conventions_test report_statistics_test report_intervals_test)
  posebench_test(${report_test}
    SRCS ${report_test}.cc
    DEPS posebench_testing_reports posebench_reports nlohmann_json::nlohmann_json posebench_opencv
    LABELS e2e)
  add_dependencies(${report_test} posebench)
endforeach()

# The demo gated against its committed golden results with zero tolerance (issue: self-gate).
posebench_test(demo_golden_test
  SRCS demo_golden_test.cc
  DEPS posebench_testing
  LABELS e2e)
target_compile_definitions(demo_golden_test PRIVATE
  POSEBENCH_DEMO_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden/demo_results.json")
add_dependencies(demo_golden_test posebench)

# Known answers on the synthetic dataset, read back through the loaders.
posebench_test(synth_known_answers_test
  SRCS synth_known_answers_test.cc
  DEPS posebench_testing posebench_synth posebench_eval
  LABELS e2e)

# Predictors (docs/predictors.md): predict, ablate and predictors end to end.
posebench_test(predict_e2e_test
  SRCS predict_e2e_test.cc
  DEPS posebench_testing posebench_eval posebench_loaders nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(predict_e2e_test posebench)

# The network predictors (videopose_transformer, convgru) on synthetic feature dumps.
posebench_test(net_predictor_e2e_test
  SRCS net_predictor_e2e_test.cc
  DEPS posebench_testing posebench_synth posebench_synth_heads posebench_baselines posebench_loaders
    nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(net_predictor_e2e_test posebench)
add_subdirectory(fuzz)

# The command tables of posebench and posebench-vision agree with `posebench help`.
posebench_test(commands_e2e_test
  SRCS commands_e2e_test.cc
  DEPS posebench_testing
  LABELS e2e)
add_dependencies(commands_e2e_test posebench)

# posebench weights (docs/feature-dump.md): the heads tried from the CLI alone.
posebench_test(weights_e2e_test
  SRCS weights_e2e_test.cc
  DEPS posebench_testing posebench_synth posebench_eval
  LABELS e2e)
add_dependencies(weights_e2e_test posebench)

# Every command line of docs/feature-dump.md and docs/features.md runs as written.
posebench_test(docs_commands_e2e_test
  SRCS docs_commands_e2e_test.cc
  DEPS posebench_testing posebench_synth
  LABELS e2e)
target_compile_definitions(docs_commands_e2e_test PRIVATE
  POSEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POSEBENCH_FEATURE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/features")
add_dependencies(docs_commands_e2e_test posebench)

# What predict says about a dump predictor's inputs (docs/predictors.md).
posebench_test(predictor_messages_e2e_test
  SRCS predictor_messages_e2e_test.cc
  DEPS posebench_testing posebench_synth
  LABELS e2e)
add_dependencies(predictor_messages_e2e_test posebench)

# Issue 13: hostile inputs end to end (docs/reliability.md).
posebench_test(hostile_inputs_e2e_test
  SRCS hostile_inputs_e2e_test.cc
  DEPS posebench_testing nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(hostile_inputs_e2e_test posebench)

# Interruption (docs/reliability.md): SIGKILL at random moments, SIGINT/SIGTERM, exit 130.
posebench_test(interrupt_e2e_test
  SRCS interrupt_e2e_test.cc
  DEPS posebench_testing nlohmann_json::nlohmann_json fmt::fmt
  LABELS e2e)
add_dependencies(interrupt_e2e_test posebench)

# Determinism (docs/reliability.md): the same bytes for --threads 1 and 2 and across runs.
posebench_test(determinism_e2e_test
  SRCS determinism_e2e_test.cc
  DEPS posebench_testing fmt::fmt
  LABELS e2e)
add_dependencies(determinism_e2e_test posebench)

# posebench features (docs/features.md): ONNX backbone -> feature dump -> the heads, end to end.
posebench_test(features_e2e_test
  SRCS features_e2e_test.cc
  DEPS posebench_testing posebench_synth posebench_synth_heads posebench_nets
  LABELS e2e)
target_compile_definitions(features_e2e_test PRIVATE
  POSEBENCH_FEATURE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/features")
add_dependencies(features_e2e_test posebench)

# Sharded runs and merge (docs/sweeps.md): evaluate, predict, ablate --shard i/4 + merge equal the
# unsharded outputs; merge's refusals; a sweep through GNU parallel when it is installed.
posebench_test(shard_e2e_test
  SRCS shard_e2e_test.cc
  DEPS posebench_testing posebench_core nlohmann_json::nlohmann_json fmt::fmt
  LABELS e2e)
target_compile_definitions(shard_e2e_test PRIVATE POSEBENCH_TEST_BIN="$<TARGET_FILE:posebench>")
add_dependencies(shard_e2e_test posebench)

# posebench visualize (docs/visualize.md): projections against the synthetic renderer, pixel
# equality with the ground truth, a pixel hash, the command end to end.
posebench_test(visualize_e2e_test
  SRCS visualize_e2e_test.cc
  DEPS posebench_testing posebench_synth posebench_reports posebench_eval posebench_loaders_images posebench_opencv
  LABELS e2e)
add_dependencies(visualize_e2e_test posebench)

# VSD against bop_toolkit's own functions (tests/bop_reference/vsd_reference.py stored the
# reference errors; docs/metrics.md, "VSD").
posebench_test(vsd_reference_test
  SRCS vsd_reference_test.cc
  DEPS posebench_testing posebench_synth posebench_metrics nlohmann_json::nlohmann_json)
target_compile_definitions(vsd_reference_test PRIVATE
  POSEBENCH_VSD_REFERENCE="${PROJECT_SOURCE_DIR}/tests/data/bop_reference/vsd_reference.json")
