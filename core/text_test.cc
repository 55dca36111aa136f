#include "core/text.h"

#include <gtest/gtest.h>

namespace posebench {
namespace {

TEST(Text, ParseIsStrict) {
  EXPECT_EQ(ParseDouble(" 1.5 "), 1.5);
  EXPECT_EQ(ParseDouble("-2e-3"), -2e-3);
  EXPECT_FALSE(ParseDouble("1.5x").has_value());
  EXPECT_FALSE(ParseDouble("").has_value());
  EXPECT_EQ(ParseInt("42"), 42);
  EXPECT_FALSE(ParseInt("4.2").has_value());
}

TEST(Text, Split) {
  EXPECT_EQ(SplitWhitespace("  a b\t c \r\n").size(), 3u);
  EXPECT_EQ(Split("a,,b", ',').size(), 3u);
  EXPECT_EQ(Trim("  x \n"), "x");
}

}  // namespace
}  // namespace posebench
