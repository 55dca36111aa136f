#include "nets/windows.h"
#include "tests/support/test_data.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "nets/feature_dump.h"
#include "tests/support/input_error_testing.h"

namespace posebench::nets {
namespace {

using testing_support::ExpectInputError;

TEST(WindowFrameIds, OfficialRule) {
  // range(max(1, t - L s), t + 1, s)[-L:], front padded with the first frame.
  EXPECT_EQ(WindowFrameIds(10, 3, 1, 1), (std::vector<int64_t>{8, 9, 10}));
  EXPECT_EQ(WindowFrameIds(10, 3, 2, 1), (std::vector<int64_t>{6, 8, 10}));
  EXPECT_EQ(WindowFrameIds(2, 5, 1, 1), (std::vector<int64_t>{1, 1, 1, 1, 2}));
  EXPECT_EQ(WindowFrameIds(1, 3, 1, 1), (std::vector<int64_t>{1, 1, 1}));
  EXPECT_EQ(WindowFrameIds(7, 1, 3, 1), (std::vector<int64_t>{7}));
  // Near the start with a step, the window still ends at t (docs/feature-dump.md).
  EXPECT_EQ(WindowFrameIds(8, 5, 3, 1), (std::vector<int64_t>{2, 2, 2, 5, 8}));
  EXPECT_EQ(WindowFrameIds(7, 5, 3, 1), (std::vector<int64_t>{1, 1, 1, 4, 7}));
}

TEST(UsableBox, InsideAndLargerThanTwoPixels) {
  EXPECT_TRUE(UsableBox({10, 10, 20, 20}, 640, 480));
  EXPECT_FALSE(UsableBox({10, 10, 12, 20}, 640, 480));  // width 2
  EXPECT_FALSE(UsableBox({10, 10, 20, 12}, 640, 480));
  EXPECT_FALSE(UsableBox({630, 10, 641, 20}, 640, 480));
  EXPECT_FALSE(UsableBox({-1, 10, 20, 20}, 640, 480));
  EXPECT_TRUE(UsableBox({0, 0, 640, 480}, 640, 480));
}

// Frames 1..4, two slots: class 3 everywhere, class 5 missing in frame 2.
FeatureDump SmallDump() {
  FeatureDump d;
  d.path = "mem.safetensors";
  d.frame_ids = {1, 2, 3, 4};
  d.slots = 2;
  d.class_ids = {3, 5, 3, -1, 5, 3, 3, 5};
  for (int i = 0; i < 8; ++i) d.boxes.insert(d.boxes.end(), {10, 10, 50, 60});
  d.feature_shape = {2};
  for (int i = 0; i < 16; ++i) d.features.push_back(static_cast<float>(i));
  d.metadata = {{"backbone", "test"}, {"box_source", "gt"}};
  return d;
}

TEST(BuildWindows, ObjectsMissingInAWindowFrameAreMisses) {
  const FeatureDump d = SmallDump();
  WindowRules rules;
  rules.length = 3;
  const KeyframeWindows kw = BuildWindows(d, 3, rules);  // frame 4: window 2, 3, 4
  ASSERT_EQ(kw.windows.size(), 1u);
  EXPECT_EQ(kw.windows[0].class_id, 3);
  EXPECT_EQ(kw.windows[0].frames, (std::vector<int64_t>{1, 2, 3}));
  EXPECT_EQ(kw.windows[0].slots, (std::vector<int64_t>{0, 1, 0}));
  EXPECT_EQ(kw.missed, (std::vector<int64_t>{5}));
  rules.present_frames_only = true;
  const KeyframeWindows present = BuildWindows(d, 3, rules);
  ASSERT_EQ(present.windows.size(), 2u);
  EXPECT_EQ(present.windows[1].class_id, 5);
  EXPECT_EQ(present.windows[1].frames, (std::vector<int64_t>{2, 3}));
  EXPECT_TRUE(present.missed.empty());
}

TEST(BuildWindows, AFrameMissingFromTheDumpIsAnError) {
  FeatureDump d = SmallDump();
  d.frame_ids = {1, 2, 4, 5};
  WindowRules rules;
  rules.length = 3;
  ExpectInputError([&] { BuildWindows(d, 3, rules); },
                   {"mem.safetensors", "frame 3", "window of frame 5"});
}

TEST(FeatureDump, RoundTripAndValidation) {
  const std::string path = (std::filesystem::path(posebench::testing_support::TestTempDir()) /
                            "posebench_nets_dump_test.safetensors")
                               .string();
  FeatureDump d = SmallDump();
  WriteFeatureDump(d, path);
  const FeatureDump r = ReadFeatureDump(path);
  EXPECT_EQ(r.frame_ids, d.frame_ids);
  EXPECT_EQ(r.class_ids, d.class_ids);
  EXPECT_EQ(r.boxes, d.boxes);
  EXPECT_EQ(r.features, d.features);
  EXPECT_EQ(r.feature_shape, d.feature_shape);
  EXPECT_EQ(r.IndexOf(3), 2);
  EXPECT_EQ(r.IndexOf(7), -1);

  d.class_ids[1] = 3;  // class 3 twice in frame 1
  WriteFeatureDump(d, path);
  ExpectInputError([&] { ReadFeatureDump(path); }, {path, "class_ids", "frame 1", "twice"});
  d = SmallDump();
  d.frame_ids = {1, 3, 2, 4};
  WriteFeatureDump(d, path);
  ExpectInputError([&] { ReadFeatureDump(path); }, {"frame_ids", "increasing"});
  d = SmallDump();
  d.metadata.erase("backbone");
  WriteFeatureDump(d, path);
  ExpectInputError([&] { ReadFeatureDump(path); }, {"backbone"});
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace posebench::nets
