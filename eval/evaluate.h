// Evaluation: match each method's estimates to the ground truth, frame by frame, and compute
// every instance's errors (metrics/) in parallel, then summarise (eval/summary.h).
//
// Matching follows the YCB-Video toolbox (evaluate_poses_keyframe.m): for each ground-truth
// instance, the method's estimate of the same class in the same frame; none -> a miss (+inf).
// What the toolbox leaves implicit is a named, counted policy here:
//  - several estimates of one class in a frame: `duplicate_policy` picks one (by default the
//    highest-scoring valid one: a valid estimate wins over an invalid duplicate whatever the
//    scores); the others are counted as duplicates;
//  - estimates of classes absent from the frame's ground truth are ignored and counted;
//  - invalid estimates (zero quaternion, non-finite values, not a rotation) are kept: the
//    instance is a failure (all errors +inf, status "invalid") and counted.
// Results are bit-identical whatever the thread count: every instance is computed on its own and
// written to its own slot; summaries run sequentially in frame order.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "eval/results.h"
#include "loaders/dataset/dataset.h"
#include "loaders/dumps/result_dump.h"

namespace posebench {

enum class DuplicatePolicy { kHighestScore, kFirst, kError };
const char* DuplicatePolicyName(DuplicatePolicy policy);
// "highest-score" | "first" | "error"; UsageError otherwise.
DuplicatePolicy ParseDuplicatePolicy(const std::string& name);

struct EvaluateOptions {
  SummaryOptions summary;  // max threshold, symmetric set for ADD(-S)
  DuplicatePolicy duplicate_policy = DuplicatePolicy::kHighestScore;
  // A frame missing from the dataset or from a method's results is an InputError naming the
  // file, unless allow_missing. Then a frame missing from a method's results is counted and its
  // instances are misses; a frame missing from the dataset is skipped and recorded
  // (provenance.missing_frame_list): its instances cannot be known, so they are in no n.
  bool allow_missing = false;
  // An invalid estimate (zero quaternion, NaN or inf, not a rotation) is by default a counted
  // failure; with invalid_is_error it is an InputError naming the file and row.
  bool invalid_is_error = false;
  int threads = 0;                   // 0: OpenMP's default (all cores)
  std::ostream* progress = nullptr;  // stderr for the CLI; nullptr for quiet
  bool Check(std::string* error) const;
};

struct MethodInput {
  std::string name;
  std::string spec;  // as given on the command line, for provenance
  std::unique_ptr<ResultDump> dump;
};

// Fills methods, options and the dataset part of provenance; the caller adds the rest
// (version, date, command line).
ResultsFile Evaluate(const Dataset& dataset, const std::vector<FrameId>& frames,
                     const std::vector<MethodInput>& methods, const EvaluateOptions& options);

// Matching of one frame (exposed for tests): for each ground-truth instance the index of the
// chosen estimate in `estimates.estimates`, or -1 for a miss; counts events into `events`.
std::vector<int> MatchFrame(const FrameGt& gt, const FrameEstimates& estimates,
                            DuplicatePolicy policy, MethodEvents& events);

}  // namespace posebench
