// Internal to gate/: the checks of one value, shared by the summary checks (gate.cc) and the
// BOP19 Average Recall checks (gate_bop19.cc), so that both read and judge alike.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "eval/results.h"
#include "gate/gate.h"
#include "gate/gate_config.h"

namespace posebench::gate_internal {

// A drop check of `metric` from its stored values (`b_stored`, `c_stored`; gate units through
// GateUnitsScale), its limit options.DropLimit(object, metric), verdict and reason: a drop above
// the limit fails, one near it or an improvement above warn_improvement warns.
GateCheck DropCheck(const GateOptions& options, const std::string& method,
                    const std::string& object, GateMetric metric, double b_stored, double c_stored);

// Exact mode: one check per number; any difference (up or down) of the stored values fails.
// `scale` converts stored values to the gate units shown; NaN is "absent".
GateCheck ExactCheck(const std::string& method, const std::string& object,
                     const std::string& quantity, const std::string& unit, double b, double c,
                     double scale = 1.0);

// An absolute floor: `current` (gate units) >= `min`; `baseline` NaN when absent.
GateCheck FloorCheck(const std::string& method, const std::string& object, GateMetric metric,
                     double baseline, double current, double min);

// The BOP19 checks of one method (gate_bop19.cc): drops of the BOP19 ARs gated (those named in
// options.metrics, and with options.bop_max_drop every AR of the baseline's record) on ALL and
// every object row (options.objects, else every object of the baseline's record), or in exact
// mode every AR, per-object AR and count of the record. Adds the objects checked to
// `checked_objects`; counts in `untested` the drop checks a paired test cannot cover (BOP19 records
// have no per-instance intervals). InputError naming the file for a method without a bop19 record,
// a metric or object gated that a file lacks, changed target counts (unless allow_count_change:
// then a note) or a different image_width / max_sym_disc_step.
void AddBop19MethodChecks(const MethodResult& base, const MethodResult& cur,
                          const GateOptions& options, const std::string& baseline_source,
                          const std::string& current_source, std::set<std::string>& checked_objects,
                          GateResult& result, int& untested);

// A floor on a BOP19 AR: the value of `floor.object` in the current file's record.
GateCheck Bop19FloorCheck(const MethodResult* base, const MethodResult& cur, const GateFloor& floor,
                          const std::string& current_source);

}  // namespace posebench::gate_internal
