#include "core/frame.h"

#include <gtest/gtest.h>

namespace posebench {
namespace {

TEST(FrameId, ParseAndPrint) {
  const auto id = FrameId::Parse("0048/000001");
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(id->scene, 48);
  EXPECT_EQ(id->frame, 1);
  EXPECT_EQ(id->ToString(), "0048/000001");
  EXPECT_FALSE(FrameId::Parse("0048-000001").has_value());
  EXPECT_FALSE(FrameId::Parse("48/").has_value());
  EXPECT_FALSE(FrameId::Parse("a/1").has_value());
  EXPECT_FALSE(FrameId::Parse("1/-1").has_value());
  EXPECT_LT(FrameId({48, 2}), FrameId({49, 1}));
}

}  // namespace
}  // namespace posebench
