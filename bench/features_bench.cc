// Backbone + head frame rates (the paper's Table 3 measured in one place, docs/performance.md
// "Backbone + head"): per frame, the ROI features of N objects from an ONNX backbone through
// OpenCV dnn (features/extractor.h, roi=crop, 224 x 224 crops for VGG16, 32 x 32 for the small
// backbone), then the VideoPose transformer head (random weights at the paper's size, L = 5)
// over the window. The reference in the same binary is the backbone alone.
//   small: tests/data/features/small_backbone.onnx (2 convs, 16 features)
//   vgg16: torchvision VGG16's 13 convs + global mean (512 features), random weights, exported
//          by `cmake --build build --target features_bench_vgg16` (scripts/make-onnx-fixtures
//          --vgg16, needs python3-torch) into the build folder; skipped when absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include <opencv2/core.hpp>

#include "features/extractor.h"
#include "nets/temporal_head.h"
#include "synth/heads/synthetic_weights.h"

namespace posebench {
namespace {

constexpr int64_t kWindow = 5;

struct Model {
  const char* name;
  std::string path;
  int input_size;
};

Model Small() { return {"small", POSEBENCH_SMALL_BACKBONE, 32}; }
Model Vgg16() { return {"vgg16", POSEBENCH_VGG16_BACKBONE, 224}; }

cv::Mat RandomImage() {
  cv::Mat image(480, 640, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  return image;
}

std::vector<std::array<float, 4>> Boxes(int64_t n) {
  std::vector<std::array<float, 4>> boxes;
  for (int64_t i = 0; i < n; ++i) {
    const float x = 40.0f + 70.0f * static_cast<float>(i);
    boxes.push_back({x, 120.0f, x + 90.0f, 230.0f});
  }
  return boxes;
}

// The window dump of the last kWindow frames (each frame's features as just computed).
nets::FeatureDump WindowDump(const std::vector<float>& features, const std::vector<int64_t>& shape,
                             int64_t n) {
  nets::FeatureDump d;
  d.path = "bench";
  d.slots = n;
  d.feature_shape = shape;
  for (int64_t f = 0; f < kWindow; ++f) {
    d.frame_ids.push_back(f + 1);
    for (int64_t s = 0; s < n; ++s) {
      d.class_ids.push_back(s + 1);
      const float x = 40.0f + 70.0f * static_cast<float>(s);
      d.boxes.insert(d.boxes.end(), {x, 120.0f, x + 90.0f, 230.0f});
    }
    d.features.insert(d.features.end(), features.begin(), features.end());
  }
  return d;
}

void Run(benchmark::State& state, const Model& model, bool with_head) {
  if (!std::filesystem::exists(model.path)) {
    state.SkipWithError(
        ("no " + model.path + ": cmake --build build --target features_bench_" + model.name)
            .c_str());
    return;
  }
  const int64_t n = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  features::FeatureOptions options;
  options.input_size = model.input_size;
  options.threads = threads;
  features::FeatureExtractor extractor(model.path, options);
  const cv::Mat image = RandomImage();
  const std::vector<std::array<float, 4>> boxes = Boxes(n);
  std::vector<int64_t> shape;
  std::vector<float> features = extractor.Extract(image, {}, boxes, &shape);
  synth::TransformerSizes sizes;  // the paper's head: D 768, 4 blocks, 4 heads
  sizes.d_in = shape[0];
  nets::HeadOptions head_options;
  head_options.threads = threads;
  const nets::SafetensorsFile weights =
      nets::SafetensorsFile::Parse(synth::RandomTransformerWeights(sizes, 1).Serialize(), "random");
  const std::unique_ptr<nets::TemporalHead> head = nets::LoadHead(weights, head_options, nullptr);
  nets::WindowRules rules;
  rules.length = kWindow;
  for (auto _ : state) {
    features = extractor.Extract(image, {}, boxes, &shape);
    if (with_head) {
      const nets::FeatureDump dump = WindowDump(features, shape, n);
      head->BeginSequence();
      benchmark::DoNotOptimize(nets::EstimateKeyframe(*head, dump, kWindow - 1, rules,
                                                      nets::TranslationMode::kLearnRefine,
                                                      {1066.778, 1067.487, 312.9869, 241.3109}));
    }
    benchmark::DoNotOptimize(features.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["objects/frame"] = static_cast<double>(n);
}

void Args(benchmark::internal::Benchmark* b, bool large) {
  for (int64_t threads : {1, 2}) {
    for (int64_t n : {1, 3, 6}) {
      if (!large || n < 6) b->Args({n, threads});  // VGG16: ~31 GFLOP a crop
    }
  }
  b->ArgNames({"objects", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
  if (large) b->Iterations(3);
}

BENCHMARK_CAPTURE(Run, small_backbone_only, Small(), false)->Apply([](auto* b) { Args(b, false); });
BENCHMARK_CAPTURE(Run, small_backbone_head, Small(), true)->Apply([](auto* b) { Args(b, false); });
BENCHMARK_CAPTURE(Run, vgg16_backbone_only, Vgg16(), false)->Apply([](auto* b) { Args(b, true); });
BENCHMARK_CAPTURE(Run, vgg16_backbone_head, Vgg16(), true)->Apply([](auto* b) { Args(b, true); });

}  // namespace
}  // namespace posebench

BENCHMARK_MAIN();
