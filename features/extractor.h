// ROI features from an ONNX backbone run through OpenCV's dnn module (docs/features.md): the
// VideoPose pipeline (models/model.py get_roi_features) without Python. Per frame:
//   roi=crop         the image is normalised, each object's box is cut out and resized by ROI
//                    align to input_size x input_size (VideoPose's Swin/BEiT path), the crops go
//                    through the network as one batch [N, 3, S, S]; with depth=concat the depth
//                    crops (metres x depth_scale, 3 channels) go through it too and the two
//                    features are concatenated (VideoPose's use_depth).
//   roi=feature_map  the whole normalised image goes through the network [1, 3, H, W] and each
//                    box is pooled from its output map by ROI align to roi_size x roi_size
//                    (VideoPose's PoseCNN path).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/options_schema.h"
#include "features/roi_align.h"

namespace posebench::features {

enum class RoiMode { kCrop, kFeatureMap };

struct FeatureOptions {
  RoiMode roi = RoiMode::kCrop;
  int input_size = 224;        // crop side (model.py: output_size = (224, 224))
  int roi_size = 12;           // feature_map: pooled side (model.py: output_size = (12, 12))
  float spatial_scale = 0.0f;  // feature_map: 0 = map height / image height (model.py: ratio)
  int sampling_ratio = -1;     // torchvision's default (adaptive)
  bool aligned = false;        // model.py calls roi_align with torchvision's default, False
  double box_padding = 0.0;    // fraction of the box's width/height added on each side
  std::array<float, 3> mean = {0.485f, 0.456f, 0.406f};  // in the network's channel order
  std::array<float, 3> std = {0.229f, 0.224f, 0.225f};
  double pixel_scale = 1.0 / 255.0;  // 8-bit value x pixel_scale, then (x - mean) / std
  bool bgr = false;                  // channel order of the network input (false: RGB)
  bool depth = false;                // depth=concat
  double depth_scale = 1.0;          // metres x depth_scale (dataloader.py: png / factor_depth)
  std::string output;                // ONNX output name; empty: the network's last output
  int threads = 0;                   // cv::setNumThreads; 0: OpenCV's default
  bool Check(std::string* error) const;
};

// The `--set KEY=VALUE` keys, in the one option schema (core/options_schema.h): name, type,
// default (as text) and meaning; the network predictors' backbone= mode declares them as they are.
const std::vector<OptionSpec>& FeatureOptionTable();

// Options from `--set` values (keys of FeatureOptionTable; defaults for the others), checked by
// ParseOptions (core/options_schema.h). Unknown key or bad value: UsageError naming the key
// (did-you-mean for keys and choices).
FeatureOptions ParseFeatureOptions(const std::map<std::string, std::string>& settings);

// "[1, 16]"
std::string ShapeString(const std::vector<int64_t>& shape);

class FeatureExtractor {
 public:
  // Imports `onnx_path` (InputError naming it when OpenCV cannot read or import it).
  FeatureExtractor(std::string onnx_path, FeatureOptions options);
  ~FeatureExtractor();
  FeatureExtractor(const FeatureExtractor&) = delete;
  FeatureExtractor& operator=(const FeatureExtractor&) = delete;

  const std::string& path() const { return path_; }
  const FeatureOptions& options() const { return options_; }
  // "small_backbone.onnx, roi=crop 224, depth" (the dump's metadata "backbone").
  std::string Description() const;

  // The features of `boxes_xyxy` (pixels) in one frame: `color` CV_8UC3 BGR (as OpenCV reads
  // it), `depth_m` CV_32FC1 metres (only read with depth=concat). Returns [N · size] floats;
  // `*shape` gets the per-object shape (trailing 1s of the network output dropped). A network
  // that fails on the input, or an output of the wrong rank, is an InputError naming the model
  // and the shapes.
  std::vector<float> Extract(const cv::Mat& color, const cv::Mat& depth_m,
                             const std::vector<std::array<float, 4>>& boxes_xyxy,
                             std::vector<int64_t>* shape);

  // The normalised image, CV_32F [1, 3, H, W] in the network's channel order.
  cv::Mat NormalisedImage(const cv::Mat& color) const;
  // The network on an NCHW blob; InputError naming the model and the blob's shape on failure.
  cv::Mat Forward(const cv::Mat& blob);

 private:
  std::vector<float> ExtractCrops(const cv::Mat& color, const cv::Mat& depth_m,
                                  const std::vector<std::array<float, 4>>& boxes,
                                  std::vector<int64_t>* shape);
  std::vector<float> ExtractFromMap(const cv::Mat& color,
                                    const std::vector<std::array<float, 4>>& boxes,
                                    std::vector<int64_t>* shape);
  std::array<float, 4> Padded(const std::array<float, 4>& box) const;

  struct Net;
  std::string path_;
  FeatureOptions options_;
  std::unique_ptr<Net> net_;
};

// Dims of an N-d cv::Mat.
std::vector<int64_t> MatShape(const cv::Mat& m);

}  // namespace posebench::features
