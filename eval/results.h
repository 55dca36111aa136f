// The results file (docs/results-format.md): schema "posebench.results/1". Per-instance errors
// are saved first; summaries are derived from them, and tables, plots and gates read this file
// without re-evaluating. Infinite errors (misses, invalid estimates) are written as JSON null.
#pragma once

#include <cstdint>
#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "eval/summary.h"

namespace posebench {

inline constexpr const char* kResultsSchema = "posebench.results/1";

// Counted events of one method's run (nothing is skipped silently).
struct MethodEvents {
  int64_t estimates = 0;          // estimates read
  int64_t duplicates = 0;         // estimates dropped by the duplicate policy
  int64_t ignored_estimates = 0;  // estimates of classes absent from the frame's ground truth
  int64_t invalid_estimates = 0;  // zero quaternion, non-finite value, not a rotation
  int64_t missing_frames = 0;     // frames without a result file (only with --allow-missing)
};

struct MethodResult {
  std::string name;
  std::string spec;              // the --method argument as given
  std::string duplicate_policy;  // e.g. "highest-score"
  MethodEvents events;
  Summary summary;
  std::vector<InstanceRecord> instances;
};

struct ResultsProvenance {
  std::string posebench_version;
  std::string created;  // ISO 8601 UTC
  std::string dataset;  // dataset root as given
  std::string layout;   // "ycbv" | "bop" | "synthetic"
  std::string frames;   // frame list as given (path or name)
  int64_t frame_count = 0;
  int64_t missing_frames = 0;  // frames absent from the dataset (only with --allow-missing)
  std::string command_line;
};

struct ResultsFile {
  std::string schema = kResultsSchema;
  ResultsProvenance provenance;
  SummaryOptions options;
  std::vector<MethodResult> methods;

  const MethodResult* FindMethod(const std::string& name) const;
};

void WriteResultsJson(const ResultsFile& results, std::ostream& out);
// Throws InputError naming `source` and the JSON path of the offending field ("methods[1].name")
// for a schema mismatch, a missing field or a wrong type.
ResultsFile ReadResultsJson(std::istream& in, const std::string& source);
ResultsFile ReadResultsJson(const std::string& path);

}  // namespace posebench
