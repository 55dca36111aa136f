// Progress: a stream that is not a terminal (a log) gets plain '\n'-terminated lines, never '\r';
// a terminal gets the line redrawn in place (issue 28 item 10).
#include "core/progress.h"

#include <sstream>
#include <thread>

#include <gtest/gtest.h>

namespace posebench {
namespace {

// Runs 10 steps, the first second in silence (the progress line starts after 1 s).
std::string RunTenSteps(ProgressStyle style) {
  std::ostringstream out;
  {
    Progress progress("test", 10, &out, style);
    progress.Add();
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    for (int k = 1; k < 10; ++k) progress.Add();
  }
  return out.str();
}

TEST(Progress, AStreamThatIsNotATerminalGetsPlainLines) {
  std::ostringstream probe;
  EXPECT_FALSE(IsTerminalStream(&probe));
  const std::string log = RunTenSteps(ProgressStyle::kAuto);
  EXPECT_EQ(log.find('\r'), std::string::npos) << log;
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n') << log;
  // One line per further tenth at most (here 2/10 ... 10/10) and the final line.
  size_t lines = 0;
  for (char c : log) lines += c == '\n' ? 1 : 0;
  EXPECT_GE(lines, 2u) << log;
  EXPECT_LE(lines, 10u) << log;
  EXPECT_NE(log.find("test: 10/10 ("), std::string::npos) << log;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    EXPECT_EQ(line.rfind("test: ", 0), 0u) << line;
  }
}

TEST(Progress, ATerminalGetsTheLineRedrawn) {
  const std::string screen = RunTenSteps(ProgressStyle::kRedraw);
  EXPECT_EQ(screen.front(), '\r') << screen;
  EXPECT_EQ(screen.back(), '\n') << screen;
}

TEST(Progress, NothingWithoutAStream) {
  Progress progress("quiet", 3, nullptr);
  progress.Add(3);
  progress.Finish();  // no stream: nothing to write to, nothing thrown
}

}  // namespace
}  // namespace posebench
