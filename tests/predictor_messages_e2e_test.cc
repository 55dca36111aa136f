// What predict says when a dump predictor's input is wrong (issue 28 items 2 and 3): the file or
// folder, the flag the user typed (--set path=, --set rois=, not evaluate's --method), and why.
#include <gtest/gtest.h>

#include "synth/synth.h"
#include "tests/support/cli_runner_testing.h"

namespace posebench {
namespace {

using testing_support::CliResult;
using testing_support::RunPosebench;

class PredictorMessagesE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing_support::FreshDir("predictor_messages_e2e"));
    synth::SynthOptions options;
    options.num_scenes = 1;
    options.frames_per_scene = 10;  // keyframes 1 and 6 (every 5th frame)
    options.model_points = 200;
    synth::WriteSyntheticDataset(options, *root_ + "/dataset");
  }
  static void TearDownTestSuite() { delete root_; }
  static std::string Path(const std::string& name) { return *root_ + "/" + name; }
  static CliResult Predict(std::vector<std::string> extra) {
    std::vector<std::string> args = {"predict", "--dataset", Path("dataset"),
                                     "--quiet", "--out",     Path("out.csv")};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunPosebench(args);
  }
  static std::string* root_;
};
std::string* PredictorMessagesE2e::root_ = nullptr;

TEST_F(PredictorMessagesE2e, ANonKeyframeNamesTheDumpAndTheKeyframeList) {
  testing_support::WriteText(Path("frames.txt"), "0048/000002\n");
  const std::string dump = Path("dataset/results_PoseCNN_RSS2018");
  const CliResult r =
      Predict({"--predictor", "posecnn", "--set", "path=" + dump, "--frames", Path("frames.txt")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(dump + ": missing a result for frame 0048/000002"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("is not in the keyframe list"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--set missing=none"), std::string::npos) << r.err;
}

TEST_F(PredictorMessagesE2e, EachLayerNamesItsOwnFlags) {
  const CliResult path = Predict({"--predictor", "posecnn", "--set", "path=" + Path("nonexist")});
  EXPECT_EQ(path.exit_code, 2);
  EXPECT_NE(path.err.find("--set path=" + Path("nonexist") + ": expected an existing folder"),
            std::string::npos)
      << path.err;
  EXPECT_EQ(path.err.find("--method"), std::string::npos) << path.err;
  const CliResult evaluate =
      RunPosebench({"evaluate", "--dataset", Path("dataset"), "--method",
                    "P=posecnn:" + Path("nonexist"), "--out", Path("out.json")});
  EXPECT_EQ(evaluate.exit_code, 2);
  EXPECT_NE(evaluate.err.find("--method P: expected an existing folder"), std::string::npos)
      << evaluate.err;
}

}  // namespace
}  // namespace posebench
