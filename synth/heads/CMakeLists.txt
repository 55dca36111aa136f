# Synthetic inputs of the network heads: weights under the official checkpoints' key names
# (random at any size, and the pose-encoding set whose output is the pose a feature encodes) and
# feature dumps of a dataset with ground truth. The demo, the tests and the benchmarks use them.
posebench_library(posebench_synth_heads
  SRCS synthetic_weights.cc synthetic_features.cc
  DEPS posebench_nets posebench_loaders_dataset posebench_core)
posebench_install_library(posebench_synth_heads synth_heads)
