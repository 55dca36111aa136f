#include "loaders/images/bop_images.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace posebench {

std::string BopDepthPath(const std::string& root, const std::string& split, const FrameId& id) {
  const std::filesystem::path dir =
      std::filesystem::path(root) / split / fmt::format("{:06d}", id.scene) / "depth";
  const std::filesystem::path png = dir / fmt::format("{:06d}.png", id.frame);
  // dataset_params.py's depth_ext: .png, itodd's .tif.
  const std::filesystem::path tif = dir / fmt::format("{:06d}.tif", id.frame);
  std::error_code ec;
  if (!std::filesystem::exists(png, ec) && std::filesystem::is_regular_file(tif, ec)) {
    return tif.string();
  }
  return png.string();
}

namespace {

BopDepthImageMm ReadDepth(const std::string& path, double depth_scale, int width, int height) {
  if (!(std::isfinite(depth_scale) && depth_scale > 0)) {
    throw InputError(path, "", fmt::format("expected depth_scale > 0, got {}", depth_scale));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "",
                     "missing depth image, which VSD needs (expected a 16-bit PNG "
                     "<split>/SSSSSS/depth/IIIIII.png for every evaluated image)");
  }
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    throw InputError(path, "", "cannot decode the depth image (expected a 16-bit PNG)");
  }
  // inout.load_depth: the image's values as float32, whatever their type (itodd's TIFFs).
  if ((image.depth() != CV_16U && image.depth() != CV_32F) || image.channels() != 1) {
    throw InputError(path, "",
                     fmt::format("expected a 16-bit single-channel depth PNG (or a 16-bit or "
                                 "float32 TIFF), got {} channel(s) of OpenCV depth {}",
                                 image.channels(), image.depth()));
  }
  if ((width > 0 && image.cols != width) || (height > 0 && image.rows != height)) {
    throw InputError(path, "",
                     fmt::format("expected a {}x{} depth image (width x height), got {}x{}", width,
                                 height, image.cols, image.rows));
  }
  const float scale = static_cast<float>(depth_scale);
  BopDepthImageMm out;
  out.width = image.cols;
  out.height = image.rows;
  std::vector<float>& mm = out.mm;
  mm.resize(static_cast<size_t>(image.cols) * image.rows);
  for (int y = 0; y < image.rows; ++y) {
    float* out_row = mm.data() + static_cast<size_t>(y) * image.cols;
    if (image.depth() == CV_16U) {
      const uint16_t* row = image.ptr<uint16_t>(y);
      for (int x = 0; x < image.cols; ++x) out_row[x] = static_cast<float>(row[x]) * scale;
    } else {
      const float* row = image.ptr<float>(y);
      for (int x = 0; x < image.cols; ++x) out_row[x] = row[x] * scale;
    }
  }
  return out;
}

}  // namespace

std::vector<float> ReadBopDepthMm(const std::string& path, double depth_scale, int width,
                                  int height) {
  return ReadDepth(path, depth_scale, width, height).mm;
}

BopDepthImageMm ReadBopDepthImageMm(const std::string& path, double depth_scale) {
  return ReadDepth(path, depth_scale, 0, 0);
}

}  // namespace posebench
