#include "eval/method_spec.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "loaders/open_dataset.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

TEST(MethodSpec, ParsesEveryFormat) {
  MethodSpec s = ParseMethodSpec("PoseCNN=posecnn:results_PoseCNN_RSS2018");
  EXPECT_EQ(s.name, "PoseCNN");
  EXPECT_EQ(s.format, "posecnn");
  EXPECT_EQ(s.path, "results_PoseCNN_RSS2018");
  EXPECT_EQ(s.option, "");
  s = ParseMethodSpec("ICP=posecnn:dir/x:poses_icp");
  EXPECT_EQ(s.path, "dir/x");
  EXPECT_EQ(s.option, "poses_icp");
  s = ParseMethodSpec("DF=densefusion:df:rois=pc");
  EXPECT_EQ(s.path, "df");
  EXPECT_EQ(s.option, "pc");
  s = ParseMethodSpec("M=bop:a.csv");
  EXPECT_EQ(s.format, "bop");
  s = ParseMethodSpec("V=videopose:vp");
  EXPECT_EQ(s.format, "videopose");
  s = ParseMethodSpec("R=poserbpf:out/rgbd:objects=024_bowl,025_mug");
  EXPECT_EQ(s.format, "poserbpf");
  EXPECT_EQ(s.path, "out/rgbd");
  EXPECT_EQ(s.option, "024_bowl,025_mug");
  s = ParseMethodSpec("R=poserbpf-log:logs");
  EXPECT_EQ(s.format, "poserbpf-log");
  EXPECT_EQ(s.path, "logs");
}

TEST(MethodSpec, RejectsBadSpecsWithTheSpecInTheMessage) {
  for (const char* bad : {"posecnn:dir", "=posecnn:dir", "X=mystery:dir", "X=posecnn",
                          "X=posecnn:dir:poses_bad", "X=bop:a.csv:opt", "X=densefusion:d:x",
                          "X=posecnn:", "X=poserbpf:d:024_bowl", "X=poserbpf-log:logs:x"}) {
    try {
      ParseMethodSpec(bad);
      FAIL() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

// Each layer names its own flags (issue 28 item 3): evaluate's --method, a dump predictor's
// --set path= and --set rois=.
TEST(OpenMethod, ErrorsNameTheFlagsOfTheLayerThatGaveTheSpec) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(testing_support::TestTempDir()) / "open_method_flags";
  fs::create_directories(root / "data" / "0048");
  fs::create_directories(root / "image_sets");
  fs::create_directories(root / "models");
  fs::create_directories(root / "dumps");
  std::ofstream(root / "image_sets" / "keyframe.txt") << "0048/000001\n";
  std::ofstream(root / "classes.txt") << "002_master_chef_can\n";
  const auto dataset = OpenYcbvDataset(root.string());
  const std::string missing = (root / "nonexistent").string();
  auto message = [&](const std::string& text, MethodSpecSource source) {
    try {
      OpenMethod(ParseMethodSpec(text), *dataset, RotationMode::kAsStored, source);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("m=posecnn:" + missing, MethodSpecSource::kMethodFlag)
                .find("--method m: expected an existing folder of result files"),
            std::string::npos);
  const std::string set_path =
      message("posecnn=posecnn:" + missing, MethodSpecSource::kPredictorSettings);
  EXPECT_NE(set_path.find("--set path=" + missing + ": expected an existing folder"),
            std::string::npos)
      << set_path;
  EXPECT_EQ(set_path.find("--method"), std::string::npos) << set_path;
  // densefusion without rois and no ROOT/results_PoseCNN_RSS2018.
  const std::string dumps = (root / "dumps").string();
  EXPECT_NE(message("m=densefusion:" + dumps, MethodSpecSource::kMethodFlag).find(":rois=DIR"),
            std::string::npos);
  const std::string rois =
      message("densefusion=densefusion:" + dumps, MethodSpecSource::kPredictorSettings);
  EXPECT_NE(rois.find("add --set rois=DIR"), std::string::npos) << rois;
  EXPECT_EQ(rois.find(":rois=DIR"), std::string::npos) << rois;
}

}  // namespace
}  // namespace posebench
