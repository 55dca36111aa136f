// The gate compares only files evaluated under one convention (docs/ci-gates.md, "Conventions"):
// a different AUC threshold, AUC kind, symmetric set, frame list or set of frames skipped as
// missing from the dataset would score as a regression or an improvement. Each difference is
// unusable input (exit 2) naming the option and both values.
#pragma once

#include <string>
#include <vector>

#include "eval/results.h"
#include "gate/gate_config.h"

namespace posebench {

// Throws InputError naming `current_source`, the field and both values when the files differ in:
//  - options.max_threshold_m (evaluate --max-threshold), options.auc_kind (--auc);
//  - options.symmetric.objects (--symmetric), unless options.allow_symmetric_change, which
//    GateOptions::Check allows only when no gated number depends on the set (ADD and ADD-S only);
//  - the frame list (provenance.frame_list_sha256; files that predate it: frame_count);
//  - the frames skipped as missing from the dataset (evaluate --allow-missing);
//  - the ground-truth instances (scene, frame, object) of a gated method, unless
//    options.allow_count_change (then a note) or options.exact (then the exact checks fail);
//    a file without instance records (trimmed) is not compared on them (a note).
// Appends notes (allowed differences, frame lists compared by count only) to `notes`.
void CheckSameConventions(const ResultsFile& baseline, const ResultsFile& current,
                          const GateOptions& options, const std::vector<std::string>& methods,
                          const std::string& baseline_source, const std::string& current_source,
                          std::vector<std::string>* notes);

}  // namespace posebench
