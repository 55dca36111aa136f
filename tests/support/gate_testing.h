// In-memory results files for the gate tests, and the lookups they share.
#pragma once

#include <string>

#include "core/error.h"
#include "eval/results.h"
#include "gate/gate.h"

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

// The check of `object` and `quantity` of one kind in `r`, or null.
inline const GateCheck* Find(const GateResult& r, const std::string& object,
                             const std::string& quantity,
                             GateCheckKind kind = GateCheckKind::kDrop) {
  for (const GateCheck& c : r.checks) {
    if (c.object == object && c.quantity == quantity && c.kind == kind) return &c;
  }
  return nullptr;
}

// The InputError message RunGate throws on base.json and cur.json, or "no InputError".
inline std::string InputErrorOf(const ResultsFile& base, const ResultsFile& cur,
                                const GateOptions& options) {
  try {
    RunGate(base, cur, options, "base.json", "cur.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

}  // namespace posebench::testing_support
