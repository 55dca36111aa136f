// Shared by the report end-to-end tests: a fixed, deterministic results file and a runner for the
// posebench binary.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "eval/results.h"
#include "tests/support/cli_runner_testing.h"

namespace posebench::testing_support {

// Three methods on the 21 YCB-Video objects, 8 instances each, errors from a formula (no
// randomness). "alpha" and "beta" are identical on 002_master_chef_can (ties); "gamma" has no
// instances of 024_bowl or 061_foam_brick (missing objects) and misses more often. Summaries use
// the densefusion symmetric set.
ResultsFile FixedResults();

// Writes FixedResults() (or `results`) to `path` as JSON.
void WriteResults(const ResultsFile& results, const std::string& path);

// The runner of every end-to-end test (tests/support/cli_runner_testing.h).
using testing_support::FreshDir;
using testing_support::ReadFile;
using testing_support::RunPosebench;
using testing_support::RunShell;
using testing_support::ShellQuote;
using RunResult = testing_support::CliResult;

// tests/golden/NAME in the source tree.
std::string GoldenPath(const std::string& name);
// Compares `actual` with the golden file; with POSEBENCH_UPDATE_GOLDEN=1 rewrites it instead.
// Returns an empty string when equal, else a message with the first differing line.
std::string CompareWithGolden(const std::string& actual, const std::string& name);

// A test with FixedResults() written to dir_/fixed.json (results_) in a fresh folder named
// after `name`, removed afterwards.
class FixedResultsTest : public ::testing::Test {
 protected:
  explicit FixedResultsTest(std::string name) : name_(std::move(name)) {}
  void SetUp() override {
    dir_ = FreshDir(name_);
    results_ = dir_ + "/fixed.json";
    WriteResults(FixedResults(), results_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Runs the command and returns stdout, failing the test on a non-zero exit.
  std::string Run(const std::vector<std::string>& args) {
    const auto r = RunPosebench(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  }

  std::string dir_;
  std::string results_;

 private:
  std::string name_;
};

}  // namespace posebench::testing_support
