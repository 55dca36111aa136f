// Scoring: per-object and pooled summaries computed from per-instance errors (bop_toolkit's
// order: errors first, scores from them). "ALL" is one pooled curve over every instance of every
// object, the YCB-Video toolbox's way; the mean of per-object AUCs is reported separately and
// labelled as such.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/frame.h"
#include "metrics/pose_errors.h"
#include "metrics/symmetry.h"

namespace posebench {

inline constexpr const char* kAllObjects = "ALL";

enum class InstanceStatus { kMatched, kMissed, kInvalid };
const char* InstanceStatusName(InstanceStatus status);

// One ground-truth instance and what the method's estimate did on it.
struct InstanceRecord {
  FrameId frame;
  std::string object;
  int class_index = 0;
  InstanceStatus status = InstanceStatus::kMissed;
  PoseErrors errors;               // all +inf unless matched
  double score = 0.0;              // of the matched estimate; 0 when none
  double visible_fraction = -1.0;  // from the dataset when known, else negative
};

// AUCs are x100 (the paper's convention) at full precision; shares are fractions in [0, 1].
struct SummaryRow {
  int64_t n = 0;
  int64_t misses = 0;
  int64_t invalid = 0;
  double add_auc = 0.0;
  double adds_auc = 0.0;
  double add_or_adds_auc = 0.0;  // ADD(-S): ADD-S for the symmetric set, ADD otherwise
  double add_lt_2cm = 0.0;       // share with ADD < 0.02 m (strict)
  double adds_lt_2cm = 0.0;      // share with ADD-S < 0.02 m (strict)
};

// Mean over objects (with n > 0) of the per-object AUCs; never the same as ALL.
struct MeanOfObjects {
  int objects = 0;
  double add_auc = 0.0;
  double adds_auc = 0.0;
  double add_or_adds_auc = 0.0;
};

struct SummaryOptions {
  double max_threshold = 0.1;  // metres; the toolbox's fixed value
  SymmetricSet symmetric;      // for ADD(-S)
};

struct Summary {
  std::map<std::string, SummaryRow> rows;  // object name -> row, plus kAllObjects
  MeanOfObjects mean_of_objects;
};

// Rows for every object that has instances, plus ALL. Deterministic in the order of `instances`.
Summary Summarize(const std::vector<InstanceRecord>& instances, const SummaryOptions& options);
SummaryRow SummarizeRow(const std::vector<const InstanceRecord*>& instances, bool symmetric,
                        double max_threshold);

}  // namespace posebench
