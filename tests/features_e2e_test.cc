// posebench features end to end on a tiny synthetic dataset with colour images: the dump it
// writes, `predict --set features=` over that dump equal to `predict --set backbone=` from the
// images in one command, a backbone whose output does not fit the head, bad --set keys, and no
// half-written output folder.
#include <algorithm>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "nets/feature_dump.h"
#include "synth/heads/synthetic_weights.h"
#include "synth/synth.h"
#include "tests/support/cli_runner_testing.h"

namespace posebench {
namespace {

using testing_support::RunPosebench;

const std::string kFixtures = POSEBENCH_FEATURE_FIXTURES;

class FeaturesE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing_support::FreshDir("features_e2e"));
    synth::SynthOptions options;
    options.num_scenes = 1;
    options.frames_per_scene = 5;
    options.model_points = 200;
    options.images = synth::SynthImages::kAll;
    synth::WriteSyntheticDataset(options, *root_ + "/data");
    synth::TransformerSizes sizes;
    sizes.d_in = 16;
    sizes.d_model = 16;
    sizes.layers = 1;
    sizes.heads = 2;
    sizes.positions = 8;
    sizes.regressor_hidden = 8;
    synth::RandomTransformerWeights(sizes, 3).Write(*root_ + "/head16.safetensors");
    sizes.d_in = 32;
    synth::RandomTransformerWeights(sizes, 3).Write(*root_ + "/head32.safetensors");
    synth::ConvGruSizes gru;
    gru.c_in = 8;  // small_encoder.onnx's channels
    gru.roi = 3;
    gru.hidden = {4};
    gru.regressor_hidden = 8;
    synth::RandomConvGruWeights(gru, 5).Write(*root_ + "/convgru.safetensors");
  }
  static void TearDownTestSuite() { delete root_; }

  static void Predict(const std::vector<std::string>& extra, testing_support::CliResult* result,
                      const std::string& predictor = "videopose_transformer") {
    std::vector<std::string> args = {
        "predict",  "--dataset", *root_ + "/data", "--frames",    "all",
        "--window", "3",         "--quiet",        "--predictor", predictor};
    args.insert(args.end(), extra.begin(), extra.end());
    *result = RunPosebench(args);
  }

  // The CSV without its last column (the measured time).
  static std::string WithoutTimes(const std::string& csv) {
    std::istringstream in(csv);
    std::string line, out;
    while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  }

  static std::string* root_;
};
std::string* FeaturesE2e::root_ = nullptr;

TEST_F(FeaturesE2e, DumpThenPredictEqualsPredictFromTheBackbone) {
  const std::string data = *root_ + "/data";
  const testing_support::CliResult features = RunPosebench(
      {"features", "--dataset", data, "--backbone", kFixtures + "/small_backbone.onnx", "--set",
       "input_size=32", "--threads", "1", "--quiet", "--out", *root_ + "/dumps"});
  ASSERT_EQ(features.exit_code, 0) << features.err;
  const nets::FeatureDump dump = nets::ReadFeatureDump(*root_ + "/dumps/0048.safetensors");
  EXPECT_EQ(dump.frames(), 5);
  EXPECT_EQ(dump.feature_shape, std::vector<int64_t>{16});
  EXPECT_EQ(dump.metadata.at("backbone"), "small_backbone.onnx, roi=crop 32");
  EXPECT_EQ(dump.metadata.at("box_source"), "gt");
  EXPECT_GT(dump.slots, 0);
  EXPECT_TRUE(std::filesystem::exists(*root_ + "/dumps/features.json"));

  testing_support::CliResult from_dump, from_images;
  Predict({"--set", "weights=" + *root_ + "/head16.safetensors", "--set",
           "features=" + *root_ + "/dumps", "--out", *root_ + "/dump.csv"},
          &from_dump);
  ASSERT_EQ(from_dump.exit_code, 0) << from_dump.err;
  Predict({"--set", "weights=" + *root_ + "/head16.safetensors", "--set",
           "backbone=" + kFixtures + "/small_backbone.onnx", "--set", "input_size=32", "--out",
           *root_ + "/images.csv"},
          &from_images);
  ASSERT_EQ(from_images.exit_code, 0) << from_images.err;
  const std::string a = WithoutTimes(testing_support::ReadFile(*root_ + "/dump.csv"));
  const std::string b = WithoutTimes(testing_support::ReadFile(*root_ + "/images.csv"));
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 5);  // header + estimates of 5 frames
  EXPECT_EQ(a, b);
}

// The PoseCNN path: the encoder on whole images, ROI align on its map, the ConvGRU head.
TEST_F(FeaturesE2e, FeatureMapDumpThenConvGruEqualsConvGruFromTheBackbone) {
  const std::string encoder = kFixtures + "/small_encoder.onnx";
  const testing_support::CliResult features = RunPosebench(
      {"features", "--dataset", *root_ + "/data", "--backbone", encoder, "--set", "roi=feature_map",
       "--set", "roi_size=3", "--quiet", "--out", *root_ + "/maps"});
  ASSERT_EQ(features.exit_code, 0) << features.err;
  EXPECT_EQ(nets::ReadFeatureDump(*root_ + "/maps/0048.safetensors").feature_shape,
            (std::vector<int64_t>{8, 3, 3}));
  testing_support::CliResult from_dump, from_images;
  Predict({"--set", "weights=" + *root_ + "/convgru.safetensors", "--set",
           "features=" + *root_ + "/maps", "--out", *root_ + "/gru_dump.csv"},
          &from_dump, "convgru");
  ASSERT_EQ(from_dump.exit_code, 0) << from_dump.err;
  Predict({"--set", "weights=" + *root_ + "/convgru.safetensors", "--set", "backbone=" + encoder,
           "--set", "roi=feature_map", "--set", "roi_size=3", "--out", *root_ + "/gru_images.csv"},
          &from_images, "convgru");
  ASSERT_EQ(from_images.exit_code, 0) << from_images.err;
  const std::string a = WithoutTimes(testing_support::ReadFile(*root_ + "/gru_dump.csv"));
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 5);
  EXPECT_EQ(a, WithoutTimes(testing_support::ReadFile(*root_ + "/gru_images.csv")));
}

TEST_F(FeaturesE2e, BackboneOutputThatDoesNotFitTheHeadNamesBothShapes) {
  testing_support::CliResult r;
  Predict({"--set", "weights=" + *root_ + "/head32.safetensors", "--set",
           "backbone=" + kFixtures + "/small_backbone.onnx", "--set", "input_size=32", "--out",
           *root_ + "/mismatch.csv"},
          &r);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("the backbone gives [16]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("takes [32]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(*root_ + "/mismatch.csv"));
}

TEST_F(FeaturesE2e, FeaturesOrBackboneExactlyOne) {
  testing_support::CliResult r;
  Predict({"--set", "weights=" + *root_ + "/head16.safetensors", "--out", *root_ + "/none.csv"},
          &r);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exactly one of features=DIR and backbone=MODEL.onnx"), std::string::npos)
      << r.err;
}

TEST_F(FeaturesE2e, BadKeysAndBadModelsAreErrorsWithoutOutput) {
  const std::string data = *root_ + "/data";
  const testing_support::CliResult key =
      RunPosebench({"features", "--dataset", data, "--backbone", kFixtures + "/small_backbone.onnx",
                    "--set", "input_sise=32", "--out", *root_ + "/bad_key"});
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_NE(key.err.find("did you mean `input_size`?"), std::string::npos) << key.err;
  const testing_support::CliResult model =
      RunPosebench({"features", "--dataset", data, "--backbone", kFixtures + "/cases.safetensors",
                    "--out", *root_ + "/bad_model"});
  EXPECT_EQ(model.exit_code, 2);
  EXPECT_NE(model.err.find("cases.safetensors"), std::string::npos) << model.err;
  // The crop backbone fed whole images gives no feature map: named shape, nothing written.
  const testing_support::CliResult map =
      RunPosebench({"features", "--dataset", data, "--backbone", kFixtures + "/small_backbone.onnx",
                    "--set", "roi=feature_map", "--quiet", "--out", *root_ + "/bad_map"});
  EXPECT_EQ(map.exit_code, 2);
  EXPECT_NE(map.err.find("got [1, 16]"), std::string::npos) << map.err;
  // A folder that is not a previous features output (no features.json) is never replaced.
  testing_support::WriteText(*root_ + "/mine/notes.txt", "keep me");
  const testing_support::CliResult foreign =
      RunPosebench({"features", "--dataset", data, "--backbone", kFixtures + "/small_backbone.onnx",
                    "--set", "input_size=32", "--quiet", "--out", *root_ + "/mine"});
  EXPECT_EQ(foreign.exit_code, 2);
  EXPECT_NE(foreign.err.find("features.json"), std::string::npos) << foreign.err;
  EXPECT_EQ(testing_support::ReadFile(*root_ + "/mine/notes.txt"), "keep me");
  EXPECT_FALSE(std::filesystem::exists(*root_ + "/bad_map"));
  for (const auto& e : std::filesystem::directory_iterator(*root_)) {
    EXPECT_EQ(e.path().filename().string().find("bad_map."), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace posebench
