#include "eval/method_spec.h"

#include <gtest/gtest.h>

#include "core/error.h"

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

}  // namespace
}  // namespace posebench
