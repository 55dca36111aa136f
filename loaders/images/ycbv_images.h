// YCB-Video frame images, read through OpenCV only when asked (evaluation never reads them):
//   -color.png  8-bit, 3 channels (OpenCV's BGR order) or 4 (BGRA)
//   -depth.png  16-bit, 1 channel; value / factor_depth (meta.mat) = metres, 0 = no depth
//   -label.png  8-bit, 1 channel; pixel = class index (0 = background)
// Format details: docs/formats-ycbv.md.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/frame.h"

namespace posebench {

// Optional size check: width/height 0 = any size.
struct ImageSize {
  int width = 0;
  int height = 0;
};

// CV_8UC3 (BGR; a BGRA file loses its alpha). InputError naming the file when it cannot be read
// or is not 8-bit with 3 or 4 channels or not of `expected` size.
cv::Mat ReadYcbvColor(const std::string& path, ImageSize expected = {});
// CV_32FC1 metres: the 16-bit value divided by factor_depth (> 0); 0 stays 0 (no depth).
cv::Mat ReadYcbvDepth(const std::string& path, double factor_depth, ImageSize expected = {});
// CV_8UC1 class indices.
cv::Mat ReadYcbvLabel(const std::string& path, ImageSize expected = {});

// The images of one frame, each read from disk on first use (not cached: call once and keep
// the result). Cheap to make; thread-safe (no mutable state).
class YcbvFrameImages {
 public:
  YcbvFrameImages(std::string root, FrameId id, double factor_depth, ImageSize expected = {});
  std::string ColorPath() const;
  std::string DepthPath() const;
  std::string LabelPath() const;
  cv::Mat Color() const { return ReadYcbvColor(ColorPath(), expected_); }
  cv::Mat DepthMetres() const { return ReadYcbvDepth(DepthPath(), factor_depth_, expected_); }
  cv::Mat Label() const { return ReadYcbvLabel(LabelPath(), expected_); }

 private:
  std::string root_;
  FrameId id_;
  double factor_depth_;
  ImageSize expected_;
};

}  // namespace posebench
