// The evaluation that `posebench evaluate` runs, shared with the Python module
// (posebench.evaluate, python/): library posebench_evaluate_run (tools/evaluate_run.cc).
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "eval/evaluate.h"
#include "loaders/open_dataset.h"

namespace posebench::cli {

struct EvaluateRequest {
  std::string dataset;
  std::string layout = "auto";
  std::string frames;  // empty or "keyframes": the dataset's default frames
  std::vector<std::string> methods;
  std::string symmetric = "densefusion";
  std::string duplicates = "highest-score";
  std::string invalid_estimates = "count";
  RotationMode rotations = RotationMode::kAsStored;  // of the dataset and of bop dumps
  std::string shard;  // --shard i/n (docs/sweeps.md); empty: the whole run
  EvaluateOptions options;
};

// Fills every field of the results file but provenance.command_line (the caller's: the CLI's
// command line, or the Python call).
ResultsFile RunEvaluation(const EvaluateRequest& request);
void PrintSummary(const ResultsFile& results, std::ostream& out);

}  // namespace posebench::cli
