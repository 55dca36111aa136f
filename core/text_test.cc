#include "core/text.h"

#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/input_error_testing.h"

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

TEST(Text, ReadLineStopsAtTheLimitBeforeReadingMore) {
  std::istringstream in("0.1 0.2\r\n\n" + std::string(100, '7') + "\nlast");
  std::string line;
  EXPECT_TRUE(ReadLine(in, line, "p.xyz", 1, 64));
  EXPECT_EQ(line, "0.1 0.2\r");
  EXPECT_TRUE(ReadLine(in, line, "p.xyz", 2, 64));
  EXPECT_EQ(line, "");
  testing_support::ExpectInputError([&] { ReadLine(in, line, "p.xyz", 3, 64); },
                                    {"p.xyz", "line 3", "expected a line of at most 64 bytes"});
  // Nothing past the limit was consumed: the stream is 65 bytes into the long line.
  EXPECT_EQ(in.tellg(), std::streampos(10 + 65));
  std::istringstream tail("last");
  EXPECT_TRUE(ReadLine(tail, line, "p.xyz", 1));
  EXPECT_EQ(line, "last");
  EXPECT_FALSE(ReadLine(tail, line, "p.xyz", 2));
  EXPECT_TRUE(tail.eof());
}

TEST(Text, IsValidUtf8) {
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_TRUE(IsValidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"));
  // cut, overlong, a surrogate, past U+10FFFF, never a lead byte
  for (const char* bad :
       {"\xc3", "\xe2\x82", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xff", "a\x80"}) {
    EXPECT_FALSE(IsValidUtf8(bad)) << bad;
  }
}

TEST(Text, Split) {
  EXPECT_EQ(SplitWhitespace("  a b\t c \r\n").size(), 3u);
  EXPECT_EQ(Split("a,,b", ',').size(), 3u);
  EXPECT_EQ(Trim("  x \n"), "x");
}

TEST(Text, EditDistance) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("evalute", "evaluate"), 1u);
  EXPECT_EQ(EditDistance("evlauate", "evaluate"), 1u);  // one transposition
}

TEST(Text, ClosestChoice) {
  const std::vector<std::string> commands = {"evaluate", "verify", "synth", "table", "gate"};
  EXPECT_EQ(ClosestChoice("evalute", commands), "evaluate");
  EXPECT_EQ(ClosestChoice("EVALUATE", commands), "evaluate");
  EXPECT_EQ(ClosestChoice("eval", commands), "evaluate");  // a prefix
  EXPECT_EQ(ClosestChoice("gaet", commands), "gate");
  EXPECT_FALSE(ClosestChoice("xyz", commands).has_value());
  EXPECT_FALSE(ClosestChoice("", commands).has_value());
  EXPECT_FALSE(ClosestChoice("g", commands).has_value());
  // '-' and '_' are alike; ties go to the first choice.
  EXPECT_EQ(ClosestChoice("add_s", {"add-s", "adds"}), "add-s");
  EXPECT_EQ(ClosestChoice("ab", {"ac", "ad"}), "ac");
}

TEST(Text, UnknownChoiceMessage) {
  EXPECT_EQ(UnknownChoiceMessage("format", "posecn", {"posecnn", "densefusion"}),
            "unknown format 'posecn' (expected one of: posecnn, densefusion; did you mean "
            "`posecnn`?)");
  EXPECT_EQ(UnknownChoiceMessage("format", "zzz", {"posecnn", "densefusion"}),
            "unknown format 'zzz' (expected one of: posecnn, densefusion)");
  EXPECT_EQ(DidYouMean("zzz", {"posecnn"}), "");
}

}  // namespace
}  // namespace posebench
