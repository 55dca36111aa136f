#include "tools/flags.h"

#include <gtest/gtest.h>

namespace posebench::cli {
namespace {

TEST(FlagNames, RenamesTheFieldToItsFlag) {
  FlagNames flags;
  flags.Add("summary.max_threshold", "--max-threshold").Add("threads", "--threads");
  EXPECT_EQ(flags.Rename("EvaluateOptions.summary.max_threshold = 0: must be finite and > 0"),
            "--max-threshold 0: must be finite and > 0");
  EXPECT_EQ(flags.Rename("EvaluateOptions.threads = -1: must be >= 0"),
            "--threads -1: must be >= 0");
  EXPECT_EQ(flags.Rename("threads = -1: must be >= 0"), "--threads -1: must be >= 0");
  // Not a field path boundary, or no mapped field: unchanged.
  EXPECT_EQ(flags.Rename("threadsx = 1: bad"), "threadsx = 1: bad");
  EXPECT_EQ(flags.Rename("other = 1: bad"), "other = 1: bad");
  EXPECT_EQ(flags.Rename("a rule about threads = 1"), "a rule about threads = 1");
}

TEST(FlagNames, LongestFieldWins) {
  FlagNames flags;
  flags.Add("max_drop", "--max-drop").Add("per_object_max_drop", "--per-object-max-drop");
  EXPECT_EQ(flags.Rename("per_object_max_drop = -1: must be a finite number >= 0"),
            "--per-object-max-drop -1: must be a finite number >= 0");
  EXPECT_EQ(flags.Rename("metrics is empty"), "metrics is empty");
  flags.Add("exact", "--exact");
  EXPECT_EQ(flags.Rename("exact: not with floors"), "--exact: not with floors");
}

TEST(OneOf, SuggestsTheClosestChoice) {
  CLI::Validator v = OneOf({"auto", "ycbv", "bop"}, "layout");
  std::string ok = "ycbv";
  EXPECT_EQ(v(ok), "");
  std::string typo = "ycb";
  EXPECT_EQ(v(typo),
            "unknown layout 'ycb' (expected one of: auto, ycbv, bop; did you mean `ycbv`?)");
}

}  // namespace
}  // namespace posebench::cli
