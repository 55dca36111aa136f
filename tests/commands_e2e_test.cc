// The two binaries' command tables (tools/command_list.h, tools/main.cc): every command
// `posebench help` lists runs `--help` through `posebench` (the light ones itself, the others
// through posebench-vision), so the listing and the tables cannot drift apart, and the light
// binary's own answers are the same as the vision binary's.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_runner_testing.h"

namespace posebench {
namespace {

using testing_support::CliResult;
using testing_support::RunPosebench;

// The command names of `posebench help` ("  NAME   summary" lines after "commands:").
std::vector<std::string> ListedCommands() {
  const CliResult help = RunPosebench({"help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  std::vector<std::string> names;
  std::istringstream in(help.out);
  std::string line;
  bool listing = false;
  while (std::getline(in, line)) {
    if (line == "commands:") {
      listing = true;
      continue;
    }
    if (!listing) continue;
    if (line.rfind("  ", 0) != 0) break;
    std::istringstream words(line);
    std::string name;
    words >> name;
    if (name != "help" && name != "version") names.push_back(name);
  }
  return names;
}

TEST(Commands, EveryListedCommandRunsItsHelpThroughPosebench) {
  const std::vector<std::string> names = ListedCommands();
  ASSERT_GE(names.size(), 16u);
  for (const std::string& name : names) {
    const CliResult r = RunPosebench({name, "--help"});
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find("posebench " + name), std::string::npos) << name << ": " << r.out;
  }
  // `posebench help NAME` is `posebench NAME --help`, for a vision command too.
  const CliResult help = RunPosebench({"help", "visualize"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_EQ(help.out, RunPosebench({"visualize", "--help"}).out);
}

TEST(Commands, AnUnknownCommandIsAUsageErrorWithTheClosestName) {
  const CliResult r = RunPosebench({"visualise"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean `visualize`?"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace posebench
