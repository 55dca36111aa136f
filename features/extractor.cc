#include "features/extractor.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace posebench::features {

struct FeatureExtractor::Net {
  cv::dnn::Net net;
  std::string output;
};

std::vector<int64_t> MatShape(const cv::Mat& m) {
  std::vector<int64_t> shape;
  for (int i = 0; i < m.dims; ++i) shape.push_back(m.size[i]);
  return shape;
}

std::string ShapeString(const std::vector<int64_t>& shape) {
  return fmt::format("[{}]", fmt::join(shape, ", "));
}

FeatureExtractor::FeatureExtractor(std::string onnx_path, FeatureOptions options)
    : path_(std::move(onnx_path)), options_(std::move(options)), net_(std::make_unique<Net>()) {
  std::string error;
  if (!options_.Check(&error)) throw UsageError("--set " + error);
  if (!std::filesystem::is_regular_file(path_)) {
    throw InputError(path_, "", "an ONNX model file (the backbone)");
  }
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  try {
    net_->net = cv::dnn::readNetFromONNX(path_);
  } catch (const cv::Exception& e) {
    throw InputError(path_, "",
                     fmt::format("an ONNX model OpenCV {} can import (docs/features.md lists what "
                                 "its importer supports): {}",
                                 CV_VERSION, e.what()));
  }
  if (net_->net.empty()) throw InputError(path_, "", "a non-empty ONNX network");
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  if (!options_.output.empty()) {
    if (net_->net.getLayerId(options_.output) < 0) {
      throw InputError(path_, "output '" + options_.output + "'",
                       "a layer or output of the network (--set output=)");
    }
    net_->output = options_.output;
  }
  if (options_.threads > 0) cv::setNumThreads(options_.threads);
}

FeatureExtractor::~FeatureExtractor() = default;

std::string FeatureExtractor::Description() const {
  const std::string name = std::filesystem::path(path_).filename().string();
  if (options_.roi == RoiMode::kFeatureMap) {
    return fmt::format("{}, roi=feature_map {}", name, options_.roi_size);
  }
  return fmt::format("{}, roi=crop {}{}", name, options_.input_size,
                     options_.depth ? ", depth=concat" : "");
}

cv::Mat FeatureExtractor::NormalisedImage(const cv::Mat& color) const {
  POSEBENCH_CHECK(color.type() == CV_8UC3);
  const int h = color.rows;
  const int w = color.cols;
  const int dims[4] = {1, 3, h, w};
  cv::Mat blob(4, dims, CV_32F);
  float* out = blob.ptr<float>();
  for (int c = 0; c < 3; ++c) {
    // OpenCV images are BGR: network channel c reads BGR channel (rgb ? 2 - c : c).
    const int source = options_.bgr ? c : 2 - c;
    const float scale = static_cast<float>(options_.pixel_scale);
    const float mean = options_.mean[static_cast<size_t>(c)];
    const float std = options_.std[static_cast<size_t>(c)];
    float* plane = out + static_cast<int64_t>(c) * h * w;
    for (int y = 0; y < h; ++y) {
      const uint8_t* row = color.ptr<uint8_t>(y);
      for (int x = 0; x < w; ++x) {
        // As torchvision: ToTensor (v / 255), then Normalize ((x - mean) / std).
        plane[static_cast<int64_t>(y) * w + x] =
            (static_cast<float>(row[3 * x + source]) * scale - mean) / std;
      }
    }
  }
  return blob;
}

cv::Mat FeatureExtractor::Forward(const cv::Mat& blob) {
  try {
    net_->net.setInput(blob);
    cv::Mat out = net_->output.empty() ? net_->net.forward() : net_->net.forward(net_->output);
    return out.clone();
  } catch (const cv::Exception& e) {
    throw InputError(path_, "",
                     fmt::format("a network that runs on input {} (roi={}, input_size={}): "
                                 "OpenCV: {}",
                                 ShapeString(MatShape(blob)),
                                 options_.roi == RoiMode::kCrop ? "crop" : "feature_map",
                                 options_.input_size, e.what()));
  }
}

std::array<float, 4> FeatureExtractor::Padded(const std::array<float, 4>& b) const {
  const float px = static_cast<float>(options_.box_padding) * (b[2] - b[0]);
  const float py = static_cast<float>(options_.box_padding) * (b[3] - b[1]);
  return {b[0] - px, b[1] - py, b[2] + px, b[3] + py};
}

std::vector<float> FeatureExtractor::Extract(const cv::Mat& color, const cv::Mat& depth_m,
                                             const std::vector<std::array<float, 4>>& boxes,
                                             std::vector<int64_t>* shape) {
  if (boxes.empty()) return {};
  return options_.roi == RoiMode::kCrop ? ExtractCrops(color, depth_m, boxes, shape)
                                        : ExtractFromMap(color, boxes, shape);
}

namespace {

// The per-object shape of a batched output [N, ...]: trailing 1s dropped ([N, 768, 1, 1] from
// a global pool gives [768]).
std::vector<int64_t> PerObjectShape(const std::vector<int64_t>& out, int64_t n,
                                    const std::string& path) {
  if (out.size() < 2 || out[0] != n) {
    throw InputError(path, "output",
                     fmt::format("a batched output [N = {}, ...] for a batch of {} crops, got {}",
                                 n, n, ShapeString(out)));
  }
  std::vector<int64_t> shape(out.begin() + 1, out.end());
  while (shape.size() > 1 && shape.back() == 1) shape.pop_back();
  return shape;
}

// ROI align of every box into a [N, C, S, S] batch.
cv::Mat CropBatch(const cv::Mat& image, const std::vector<std::array<float, 4>>& boxes,
                  const RoiAlignOptions& roi) {
  const int channels = image.size[1];
  const int dims[4] = {static_cast<int>(boxes.size()), channels, roi.output_height,
                       roi.output_width};
  cv::Mat batch(4, dims, CV_32F);
  const int64_t per_crop = static_cast<int64_t>(channels) * roi.output_height * roi.output_width;
  for (size_t i = 0; i < boxes.size(); ++i) {
    RoiAlign(image.ptr<float>(), channels, image.size[2], image.size[3], boxes[i], roi,
             batch.ptr<float>() + static_cast<int64_t>(i) * per_crop);
  }
  return batch;
}

}  // namespace

std::vector<float> FeatureExtractor::ExtractCrops(const cv::Mat& color, const cv::Mat& depth_m,
                                                  const std::vector<std::array<float, 4>>& boxes,
                                                  std::vector<int64_t>* shape) {
  RoiAlignOptions roi;
  roi.output_height = roi.output_width = options_.input_size;
  roi.sampling_ratio = options_.sampling_ratio;
  roi.aligned = options_.aligned;
  std::vector<std::array<float, 4>> padded;
  for (const auto& b : boxes) padded.push_back(Padded(b));
  const int64_t n = static_cast<int64_t>(boxes.size());
  const cv::Mat out = Forward(CropBatch(NormalisedImage(color), padded, roi));
  *shape = PerObjectShape(MatShape(out), n, path_);
  const int64_t size = static_cast<int64_t>(out.total()) / n;
  if (!options_.depth) return std::vector<float>(out.ptr<float>(), out.ptr<float>() + out.total());

  // model.py: y.repeat(3, 1, 1) (metres, not normalised), the same crops, the same network.
  POSEBENCH_CHECK(depth_m.type() == CV_32FC1 && depth_m.rows == color.rows &&
                  depth_m.cols == color.cols);
  const int dims[4] = {1, 3, depth_m.rows, depth_m.cols};
  cv::Mat depth3(4, dims, CV_32F);
  const int64_t plane = static_cast<int64_t>(depth_m.rows) * depth_m.cols;
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* row = depth_m.ptr<float>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      const float v = row[x] * static_cast<float>(options_.depth_scale);
      for (int c = 0; c < 3; ++c) {
        depth3.ptr<float>()[c * plane + static_cast<int64_t>(y) * depth_m.cols + x] = v;
      }
    }
  }
  const cv::Mat depth_out = Forward(CropBatch(depth3, padded, roi));
  POSEBENCH_CHECK(static_cast<int64_t>(depth_out.total()) == n * size);
  // torch.cat((feats, depth_feats), axis=2): per object, the colour feature then the depth one.
  std::vector<float> features;
  features.reserve(static_cast<size_t>(2 * n * size));
  for (int64_t i = 0; i < n; ++i) {
    features.insert(features.end(), out.ptr<float>() + i * size, out.ptr<float>() + (i + 1) * size);
    features.insert(features.end(), depth_out.ptr<float>() + i * size,
                    depth_out.ptr<float>() + (i + 1) * size);
  }
  (*shape)[0] *= 2;
  return features;
}

std::vector<float> FeatureExtractor::ExtractFromMap(const cv::Mat& color,
                                                    const std::vector<std::array<float, 4>>& boxes,
                                                    std::vector<int64_t>* shape) {
  const cv::Mat map = Forward(NormalisedImage(color));
  const std::vector<int64_t> dims = MatShape(map);
  if (dims.size() != 4 || dims[0] != 1) {
    throw InputError(path_, "output",
                     fmt::format("a feature map [1, C, h, w] for roi=feature_map (input [1, 3, {}, "
                                 "{}]), got {}",
                                 color.rows, color.cols, ShapeString(dims)));
  }
  RoiAlignOptions roi;
  roi.output_height = roi.output_width = options_.roi_size;
  roi.sampling_ratio = options_.sampling_ratio;
  roi.aligned = options_.aligned;
  // model.py: ratio = out_x.shape[2] / x.shape[2].
  roi.spatial_scale = options_.spatial_scale > 0.0f
                          ? options_.spatial_scale
                          : static_cast<float>(dims[2]) / static_cast<float>(color.rows);
  std::vector<std::array<float, 4>> padded;
  for (const auto& b : boxes) padded.push_back(Padded(b));
  const cv::Mat pooled = CropBatch(map, padded, roi);
  *shape = {dims[1], options_.roi_size, options_.roi_size};
  return std::vector<float>(pooled.ptr<float>(), pooled.ptr<float>() + pooled.total());
}

}  // namespace posebench::features
