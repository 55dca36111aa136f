#include "tools/demo_heads.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/json_output.h"
#include "loaders/open_dataset.h"
#include "synth/heads/synthetic_features.h"
#include "synth/heads/synthetic_weights.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kDemoScene = 48;
constexpr int kDemoFrames = 20;    // frames 1..20 of scene 48 (the dumps hold exactly those)
constexpr int kConvGruFrames = 6;  // the ConvGRU is ~20x slower: frames 15..20 only
constexpr int kWindow = 5;

}  // namespace

std::string RunDemoHeads(const std::string& dataset_root, const std::string& out_dir,
                         const std::string& control_framerates, int threads,
                         const SubcommandRunner& run) {
  const fs::path dir = fs::path(out_dir) / "heads";
  fs::create_directories(dir);
  const auto dataset = OpenYcbvDataset(dataset_root);
  auto frame_list = [&](const std::string& name, int first) {
    const std::string path = (dir / name).string();
    WriteFileAtomically(path, [&](std::ostream& os) {
      for (int f = first; f <= kDemoFrames; ++f) {
        os << fmt::format("{:04d}/{:06d}\n", kDemoScene, f);
      }
    });
    return path;
  };

  struct Head {
    std::string predictor;
    std::string label;
    std::vector<int64_t> feature_shape;
    int first_frame;
  };
  const synth::TransformerSizes transformer;  // the paper's: D 768, 4 layers, 4 heads
  const synth::ConvGruSizes convgru;
  const std::vector<Head> heads = {
      {"videopose_transformer", "D 768, 4 layers, 4 heads", {transformer.d_in}, 1},
      {"convgru",
       "512 x 12 x 12 ROIs, 2 cells of 64",
       {convgru.c_in, convgru.roi, convgru.roi},
       kDemoFrames - kConvGruFrames + 1}};

  nlohmann::json table = nlohmann::json::parse(ReadFileToString(control_framerates));
  for (const Head& head : heads) {
    const std::string weights = (dir / (head.predictor + ".safetensors")).string();
    if (head.predictor == "videopose_transformer") {
      synth::RandomTransformerWeights(transformer, 1).Write(weights);
    } else {
      synth::RandomConvGruWeights(convgru, 1).Write(weights);
    }
    SyntheticFeatureOptions options;
    options.encode_pose = false;
    options.feature_shape = head.feature_shape;
    options.max_frames_per_scene = kDemoFrames;
    const std::string features = (dir / (head.predictor + "_features")).string();
    WriteSyntheticFeatureDumps(*dataset, {kDemoScene}, features, options);
    const std::string rates = (dir / (head.predictor + "_framerates.json")).string();
    run(PredictCommand(),
        {"--dataset", dataset_root, "--predictor", head.predictor, "--set", "weights=" + weights,
         "--set", "features=" + features, "--set", fmt::format("threads={}", threads), "--frames",
         frame_list(head.predictor + "_frames.txt", head.first_frame), "--window",
         std::to_string(kWindow), "--quiet", "--framerates", rates, "--out",
         (dir / (head.predictor + "_estimates.csv")).string()});
    const nlohmann::json measured = nlohmann::json::parse(ReadFileToString(rates));
    for (nlohmann::json row : measured["rates"]) {
      row["method"] =
          fmt::format("{} ({}, random weights)", row["method"].get<std::string>(), head.label);
      table["rates"].push_back(row);
    }
    // The weights (125 MB for the transformer) and dumps are regenerated on every run.
    fs::remove(weights);
    fs::remove_all(features);
  }
  const std::string combined = (dir / "framerates.json").string();
  WriteFileAtomically(combined, [&](std::ostream& os) { os << DumpJson(table, 1) << "\n"; });
  const std::string md = (dir / "table3.md").string();
  run(TableCommand(), {"--kind", "framerate", "--framerates", combined, "--reference", "published",
                       "--format", "md", "--out", md});
  return ReadFileToString(md);
}

}  // namespace posebench::cli
