// The posebench CLI: an explicit command table (tools/main.cc, tools/command_list.h), one file
// per command.
// A command's Setup adds its options to its CLI11 subcommand and returns the function that runs
// it; that function returns the exit code (0 ok, 1 gate regression / incomplete verify) and
// throws InputError / UsageError for exit code 2.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/command_list.h"

namespace posebench::cli {

using RunFunction = std::function<int()>;

struct Command {
  const char* name;
  const char* summary;
  std::function<RunFunction(CLI::App&)> setup;
};

// The command line as typed, for provenance in output files.
const std::string& CommandLine();

Command EvaluateCommand();
Command MergeCommand();
Command VerifyCommand();
Command SynthCommand();
Command DemoCommand();
Command TableCommand();
Command CompareCommand();
Command PlotCommand();
Command ReportCommand();
Command VisualizeCommand();
Command GateCommand();
Command PredictCommand();
Command AblateCommand();
Command PredictorsCommand();
Command FeaturesCommand();
Command WeightsCommand();

}  // namespace posebench::cli
