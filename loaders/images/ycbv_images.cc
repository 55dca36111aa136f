#include "loaders/images/ycbv_images.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "loaders/ycbv/ycbv_dataset.h"

namespace posebench {
namespace {

std::string DepthName(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit unsigned";
    case CV_8S:
      return "8-bit signed";
    case CV_16U:
      return "16-bit unsigned";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "unknown";
  }
}

cv::Mat ReadImage(const std::string& path, int want_depth, std::initializer_list<int> channels,
                  const char* expected, ImageSize size) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "", fmt::format("cannot open the image (expected {})", expected));
  }
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    throw InputError(path, "", fmt::format("cannot decode the image (expected {})", expected));
  }
  bool ok = image.depth() == want_depth;
  ok = ok && std::find(channels.begin(), channels.end(), image.channels()) != channels.end();
  if (!ok) {
    throw InputError(path, "",
                     fmt::format("expected {}, got {} with {} channel(s)", expected,
                                 DepthName(image.depth()), image.channels()));
  }
  if ((size.width > 0 && image.cols != size.width) ||
      (size.height > 0 && image.rows != size.height)) {
    throw InputError(path, "",
                     fmt::format("expected a {}x{} image (width x height), got {}x{}", size.width,
                                 size.height, image.cols, image.rows));
  }
  return image;
}

}  // namespace

cv::Mat ReadYcbvColor(const std::string& path, ImageSize expected) {
  cv::Mat image = ReadImage(path, CV_8U, {3, 4}, "an 8-bit colour PNG (3 or 4 channels)", expected);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

cv::Mat ReadYcbvDepth(const std::string& path, double factor_depth, ImageSize expected) {
  if (!(std::isfinite(factor_depth) && factor_depth > 0)) {
    throw InputError(path, "", fmt::format("expected factor_depth > 0, got {}", factor_depth));
  }
  const cv::Mat raw = ReadImage(path, CV_16U, {1}, "a 16-bit single-channel depth PNG", expected);
  cv::Mat metres;
  raw.convertTo(metres, CV_32F, 1.0 / factor_depth);
  return metres;
}

cv::Mat ReadYcbvLabel(const std::string& path, ImageSize expected) {
  return ReadImage(path, CV_8U, {1}, "an 8-bit single-channel label PNG", expected);
}

YcbvFrameImages::YcbvFrameImages(std::string root, FrameId id, double factor_depth,
                                 ImageSize expected)
    : root_(std::move(root)), id_(id), factor_depth_(factor_depth), expected_(expected) {}

std::string YcbvFrameImages::ColorPath() const { return YcbvFramePath(root_, id_, "-color.png"); }
std::string YcbvFrameImages::DepthPath() const { return YcbvFramePath(root_, id_, "-depth.png"); }
std::string YcbvFrameImages::LabelPath() const { return YcbvFramePath(root_, id_, "-label.png"); }

}  // namespace posebench
