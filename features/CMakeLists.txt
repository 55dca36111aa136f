# ROI features from an ONNX backbone through OpenCV's dnn module (docs/features.md): crops and
# ROI align (exact to torchvision), the network, one frame's features, the feature dump.
posebench_library(posebench_features
  SRCS roi_align.cc extractor.cc feature_options.cc frame_features.cc
  DEPS posebench_nets posebench_loaders posebench_loaders_images posebench_core posebench_opencv_dnn
    fmt::fmt)

posebench_install_library(posebench_features features)

posebench_test(features_test
  SRCS features_test.cc
  DEPS posebench_features)
target_compile_definitions(features_test PRIVATE
  POSEBENCH_FEATURE_FIXTURES="${PROJECT_SOURCE_DIR}/tests/data/features")
