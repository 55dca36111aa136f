// In-memory results files for the gate tests.
#pragma once

#include <string>

#include "eval/results.h"

namespace posebench::testing_support {

inline SummaryRow Row(double adds_auc, double add_auc, int64_t n = 100) {
  SummaryRow r;
  r.n = n;
  r.misses = 3;
  r.invalid = 0;
  r.adds_auc = adds_auc;
  r.add_auc = add_auc;
  r.add_or_adds_auc = (adds_auc + add_auc) / 2.0;
  r.adds_lt_2cm = adds_auc / 100.0;
  r.add_lt_2cm = add_auc / 100.0;
  return r;
}

// One method "PoseCNN" with ALL, 002_master_chef_can and 024_bowl rows.
inline ResultsFile Sample() {
  ResultsFile f;
  f.provenance.frame_count = 1;
  f.provenance.frame_list_sha256 = FrameListSha256({{48, 1}});
  MethodResult m;
  m.name = "PoseCNN";
  m.spec = "PoseCNN=posecnn:dumps";
  m.duplicate_policy = "highest-score";
  m.events.estimates = 300;
  m.summary.rows[kAllObjects] = Row(90.0, 80.0, 300);
  m.summary.rows["002_master_chef_can"] = Row(92.0, 85.0);
  m.summary.rows["024_bowl"] = Row(88.0, 60.0);
  m.summary.mean_of_objects = {2, 72.5, 90.0, 81.25};
  f.methods.push_back(m);
  return f;
}

}  // namespace posebench::testing_support
