// The evaluation that `posebench evaluate` runs, shared with `posebench demo`.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "eval/evaluate.h"
#include "loaders/dataset.h"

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

std::unique_ptr<Dataset> OpenDataset(const std::string& root, const std::string& layout,
                                     RotationMode rotations = RotationMode::kAsStored);
ResultsFile RunEvaluation(const EvaluateRequest& request);
void PrintSummary(const ResultsFile& results, std::ostream& out);

}  // namespace posebench::cli
