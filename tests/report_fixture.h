// Shared by the report end-to-end tests: a fixed, deterministic results file and a runner for the
// posebench binary.
#pragma once

#include <string>
#include <vector>

#include "eval/results.h"
#include "tests/cli_runner.h"

namespace posebench::report_testing {

// Three methods on the 21 YCB-Video objects, 8 instances each, errors from a formula (no
// randomness). "alpha" and "beta" are identical on 002_master_chef_can (ties); "gamma" has no
// instances of 024_bowl or 061_foam_brick (missing objects) and misses more often. Summaries use
// the densefusion symmetric set.
ResultsFile FixedResults();

// Writes FixedResults() (or `results`) to `path` as JSON.
void WriteResults(const ResultsFile& results, const std::string& path);

// The runner of every end-to-end test (tests/cli_runner.h).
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

}  // namespace posebench::report_testing
