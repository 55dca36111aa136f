// features/ against PyTorch: the stored outputs of scripts/make-onnx-fixtures (torch 1.13,
// torchvision 0.14) for the raw network, the VideoPose crop pipeline (with and without depth),
// the feature-map pipeline and torchvision.ops.roi_align under every option combination.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/text.h"
#include "features/extractor.h"
#include "features/roi_align.h"
#include "nets/safetensors.h"
#include "tests/support/input_error_testing.h"

namespace posebench::features {
namespace {

const std::string kDir = POSEBENCH_FEATURE_FIXTURES;

const nets::SafetensorsFile& Cases() {
  static const nets::SafetensorsFile file =
      nets::SafetensorsFile::Read(kDir + "/cases.safetensors");
  return file;
}

void ExpectNear(const std::vector<float>& got, const nets::Tensor& want, float tol,
                const std::string& what) {
  ASSERT_EQ(static_cast<int64_t>(got.size()), want.NumElements()) << what;
  float worst = 0.0f;
  for (size_t i = 0; i < got.size(); ++i) {
    worst = std::max(worst, std::abs(got[i] - want.data[i]) / (1.0f + std::abs(want.data[i])));
  }
  EXPECT_LE(worst, tol) << what;
}

struct Frame {
  cv::Mat color;  // BGR
  cv::Mat depth;
  std::vector<std::array<float, 4>> boxes;
};

Frame CaseFrame() {
  const nets::Tensor rgb = Cases().Float32("image_rgb", {-1, -1, 3});
  const nets::Tensor depth = Cases().Float32("depth_m", {-1, -1});
  const nets::Tensor boxes = Cases().Float32("boxes", {-1, 4});
  const int h = static_cast<int>(rgb.shape[0]);
  const int w = static_cast<int>(rgb.shape[1]);
  Frame f;
  f.color.create(h, w, CV_8UC3);
  f.depth.create(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        f.color.at<cv::Vec3b>(y, x)[2 - c] =
            static_cast<uint8_t>(rgb.data[static_cast<size_t>((y * w + x) * 3 + c)]);
      }
      f.depth.at<float>(y, x) = depth.data[static_cast<size_t>(y * w + x)];
    }
  }
  for (int64_t i = 0; i < boxes.shape[0]; ++i) {
    f.boxes.push_back(
        {boxes.data[i * 4], boxes.data[i * 4 + 1], boxes.data[i * 4 + 2], boxes.data[i * 4 + 3]});
  }
  return f;
}

TEST(RoiAlign, EqualsTorchvisionForEveryOptionCombination) {
  const nets::Tensor input = Cases().Float32("roi_input", {-1, -1, -1, -1});
  const nets::Tensor rois = Cases().Float32("roi_boxes", {-1, 5});
  const std::string configs = *Cases().Metadata("roi_configs");
  int checked = 0;
  for (std::string_view config : Split(configs, ';')) {
    const std::vector<std::string_view> f = Split(config, ':');
    ASSERT_EQ(f.size(), 6u);
    RoiAlignOptions o;
    o.output_height = static_cast<int>(*ParseInt(f[1]));
    o.output_width = static_cast<int>(*ParseInt(f[2]));
    o.spatial_scale = static_cast<float>(*ParseDouble(f[3]));
    o.sampling_ratio = static_cast<int>(*ParseInt(f[4]));
    o.aligned = f[5] == "1";
    const nets::Tensor want = Cases().Float32(std::string(f[0]), {-1, -1, -1, -1});
    const int64_t c = input.shape[1], h = input.shape[2], w = input.shape[3];
    std::vector<float> got(static_cast<size_t>(want.NumElements()));
    const int64_t per_roi = c * o.output_height * o.output_width;
    for (int64_t r = 0; r < rois.shape[0]; ++r) {
      const int64_t batch = static_cast<int64_t>(rois.data[r * 5]);
      RoiAlign(
          input.data.data() + batch * c * h * w, c, h, w,
          {rois.data[r * 5 + 1], rois.data[r * 5 + 2], rois.data[r * 5 + 3], rois.data[r * 5 + 4]},
          o, got.data() + r * per_roi);
    }
    ExpectNear(got, want, 1e-6f, std::string(config));
    ++checked;
  }
  EXPECT_EQ(checked, 24);
}

TEST(RoiAlign, OptionsCheckNamesTheField) {
  RoiAlignOptions o;
  std::string error;
  EXPECT_TRUE(o.Check(&error));
  o.output_width = 0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_EQ(error, "output_width = 0: expected a value >= 1");
}

TEST(FeatureExtractor, NetworkEqualsPyTorch) {
  FeatureExtractor e(kDir + "/small_backbone.onnx", {});
  const nets::Tensor in = Cases().Float32("net_input", {-1, 3, -1, -1});
  const std::vector<int> dims(in.shape.begin(), in.shape.end());
  cv::Mat blob(4, dims.data(), CV_32F, const_cast<float*>(in.data.data()));
  const cv::Mat out = e.Forward(blob);
  ExpectNear(std::vector<float>(out.ptr<float>(), out.ptr<float>() + out.total()),
             Cases().Float32("net_output", {-1, 16}), 1e-5f, "net_output");
}

TEST(FeatureExtractor, CropPipelineEqualsPyTorch) {
  const Frame f = CaseFrame();
  FeatureOptions o;
  o.input_size = 32;
  FeatureExtractor e(kDir + "/small_backbone.onnx", o);
  std::vector<int64_t> shape;
  ExpectNear(e.Extract(f.color, f.depth, f.boxes, &shape),
             Cases().Float32("crop_features", {3, 16}), 1e-5f, "crop_features");
  EXPECT_EQ(shape, std::vector<int64_t>{16});
  EXPECT_EQ(e.Description(), "small_backbone.onnx, roi=crop 32");

  o.depth = true;
  FeatureExtractor with_depth(kDir + "/small_backbone.onnx", o);
  ExpectNear(with_depth.Extract(f.color, f.depth, f.boxes, &shape),
             Cases().Float32("crop_depth_features", {3, 32}), 1e-5f, "crop_depth_features");
  EXPECT_EQ(shape, std::vector<int64_t>{32});
}

TEST(FeatureExtractor, ChannelOrderAndMeanAreApplied) {
  const Frame f = CaseFrame();
  FeatureOptions o;
  o.input_size = 32;
  o.bgr = true;
  FeatureExtractor e(kDir + "/small_backbone.onnx", o);
  const cv::Mat image = e.NormalisedImage(f.color);
  // Network channel 0 is OpenCV's B with bgr, normalised with mean[0] / std[0].
  const float want =
      (static_cast<float>(f.color.at<cv::Vec3b>(2, 5)[0]) / 255.0f - 0.485f) / 0.229f;
  EXPECT_NEAR(image.ptr<float>()[2 * f.color.cols + 5], want, 1e-6f);
}

TEST(FeatureExtractor, FeatureMapPipelineEqualsPyTorch) {
  const Frame f = CaseFrame();
  FeatureOptions o;
  o.roi = RoiMode::kFeatureMap;
  o.roi_size = 4;
  FeatureExtractor e(kDir + "/small_encoder.onnx", o);
  std::vector<int64_t> shape;
  ExpectNear(e.Extract(f.color, f.depth, f.boxes, &shape),
             Cases().Float32("map_features", {3, 8, 4, 4}), 1e-5f, "map_features");
  EXPECT_EQ(shape, (std::vector<int64_t>{8, 4, 4}));
  o.aligned = true;
  o.sampling_ratio = 2;
  FeatureExtractor aligned(kDir + "/small_encoder.onnx", o);
  ExpectNear(aligned.Extract(f.color, f.depth, f.boxes, &shape),
             Cases().Float32("map_features_aligned", {3, 8, 4, 4}), 1e-5f, "aligned");
}

TEST(FeatureExtractor, BadModelAndBadInputAreInputErrors) {
  testing_support::ExpectInputError([&] { FeatureExtractor(kDir + "/cases.safetensors", {}); }, {});
  testing_support::ExpectInputError([&] { FeatureExtractor(kDir + "/missing.onnx", {}); }, {});
  // The crop backbone on a whole image gives [1, 16], not a map: an error naming the shape.
  const Frame f = CaseFrame();
  FeatureOptions o;
  o.roi = RoiMode::kFeatureMap;
  FeatureExtractor e(kDir + "/small_backbone.onnx", o);
  std::vector<int64_t> shape;
  try {
    e.Extract(f.color, f.depth, f.boxes, &shape);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("got [1, 16]"), std::string::npos) << error.what();
  }
}

TEST(FeatureOptions, UnknownKeysSuggestAndValuesAreChecked) {
  try {
    ParseFeatureOptions({{"input_sise", "32"}});
    FAIL() << "expected a UsageError";
  } catch (const UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("did you mean `input_size`?"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(ParseFeatureOptions({{"roi", "crops"}}), UsageError);
  EXPECT_THROW(ParseFeatureOptions({{"mean", "1,2"}}), UsageError);
  const FeatureOptions o = ParseFeatureOptions(
      {{"roi", "feature_map"}, {"mean", "1,2,3"}, {"aligned", "true"}, {"channel_order", "bgr"}});
  EXPECT_EQ(o.roi, RoiMode::kFeatureMap);
  EXPECT_EQ(o.mean[2], 3.0f);
  EXPECT_TRUE(o.aligned && o.bgr);
  std::string error;
  EXPECT_TRUE(FeatureOptions{}.Check(&error)) << error;
  FeatureOptions bad;
  bad.depth = true;
  bad.roi = RoiMode::kFeatureMap;
  EXPECT_FALSE(bad.Check(&error));
}

TEST(FeatureOptions, CheckUsesTheRangesOfTheOptionTable) {
  // A struct filled in code is checked against the same ranges `--set` is: depth_scale = 0 and
  // sampling_ratio = -2 were accepted by a separate list of bounds before.
  std::string error;
  FeatureOptions o;
  o.depth_scale = 0.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_EQ(error, "depth_scale=0: expected a number in (0, inf)");
  o = FeatureOptions{};
  o.sampling_ratio = -2;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_EQ(error, "sampling_ratio=-2: expected a number in [-1, 64]");
  o = FeatureOptions{};
  o.input_size = 4097;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_EQ(error, "input_size=4097: expected a number in [1, 4096]");
  o = FeatureOptions{};
  o.box_padding = 10.0;
  EXPECT_TRUE(o.Check(&error)) << error;
}

TEST(FeatureOptions, TheTableDefaultsAreTheStructDefaults) {
  std::map<std::string, std::string> defaults;
  for (const OptionSpec& spec : FeatureOptionTable()) defaults[spec.name] = spec.default_value;
  const FeatureOptions given = ParseFeatureOptions(defaults);
  const FeatureOptions o;
  EXPECT_EQ(given.roi, o.roi);
  EXPECT_EQ(given.input_size, o.input_size);
  EXPECT_EQ(given.roi_size, o.roi_size);
  EXPECT_EQ(given.spatial_scale, o.spatial_scale);
  EXPECT_EQ(given.sampling_ratio, o.sampling_ratio);
  EXPECT_EQ(given.aligned, o.aligned);
  EXPECT_EQ(given.box_padding, o.box_padding);
  EXPECT_EQ(given.mean, o.mean);
  EXPECT_EQ(given.std, o.std);
  EXPECT_EQ(given.pixel_scale, o.pixel_scale);
  EXPECT_EQ(given.bgr, o.bgr);
  EXPECT_EQ(given.depth, o.depth);
  EXPECT_EQ(given.depth_scale, o.depth_scale);
  EXPECT_EQ(given.output, o.output);
}

}  // namespace
}  // namespace posebench::features
