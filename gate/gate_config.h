// Gate settings: which summary numbers `posebench gate` checks and the limits they must hold
// (docs/ci-gates.md). Units: AUCs in points (x100, as stored in the results file); shares
// (add_lt_2cm, adds_lt_2cm, stored as fractions) in percent. Every limit, floor and delta of the
// gate is in these "gate units".
#pragma once

#include <istream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eval/summary.h"

namespace posebench {

// The BOP19 Average Recalls of a results file (evaluate --metrics bop19, eval/results.h
// Bop19Record), gated like the summary metrics, in points (AR x100): the BOP AR "ar" (mean of the
// three), "ar_vsd", "ar_mssd", "ar_mspd". Per object: the object's AR of each metric (the BOP
// table's per-object rows), and "ar" = the mean of the object's three.
enum class BopArMetric { kAr, kArVsd, kArMssd, kArMspd };
const char* BopArMetricName(BopArMetric metric);  // "ar", "ar_vsd", "ar_mssd", "ar_mspd"
// The bop19 record's metric name ("vsd", "mssd", "mspd"); nullptr for kAr.
const char* Bop19ScoreName(BopArMetric metric);
const std::vector<BopArMetric>& AllBopArMetrics();  // ar, ar_vsd, ar_mssd, ar_mspd

// What a gate checks: a summary metric (SummaryMetric, eval/summary.h: one enum, one name table,
// one parse) or a BOP19 AR. Converts implicitly from either.
class GateMetric {
 public:
  GateMetric(SummaryMetric metric) : summary_(metric) {}  // NOLINT(google-explicit-constructor)
  GateMetric(BopArMetric metric)                          // NOLINT(google-explicit-constructor)
      : is_bop_(true), bop_(metric) {}
  bool IsBop() const { return is_bop_; }
  SummaryMetric summary() const;  // only when !IsBop()
  BopArMetric bop() const;        // only when IsBop()
  friend bool operator==(const GateMetric&, const GateMetric&) = default;
  friend auto operator<=>(const GateMetric&, const GateMetric&) = default;

 private:
  bool is_bop_ = false;
  SummaryMetric summary_ = SummaryMetric::kAddsAuc;
  BopArMetric bop_ = BopArMetric::kAr;
};
std::string GateMetricName(GateMetric metric);
// The names of --metric, config files and floors: the summary metrics' (and their older
// spellings), or ar, ar_vsd, ar_mssd, ar_mspd (case-insensitive); nullopt for another name.
std::optional<GateMetric> ParseGateMetric(std::string_view name);

// The summary metrics a gate checks are those every results file stores: add_auc, adds_auc,
// add_or_adds_auc, add_lt_2cm, adds_lt_2cm; not add_or_adds_lt_01d, unknown without the objects'
// diameters. In a fixed order (the order of the exact mode and of `--metric all`).
const std::vector<SummaryMetric>& GateMetrics();
bool IsGateMetric(SummaryMetric metric);
bool IsGateMetric(GateMetric metric);  // every BOP19 AR is one
// The value of a gate metric as stored in the results file (AUC x100, share as a fraction).
double StoredMetricValue(const SummaryRow& row, SummaryMetric metric);
// Whether the metric depends on the symmetric set (the ADD(-S) metrics): such metrics cannot be
// gated under allow_symmetric_change. The BOP19 ARs do not (models_info.json symmetries).
bool DependsOnSymmetricSet(GateMetric metric);
// Factor from stored units to gate units: 1 for AUCs, 100 for shares and BOP19 ARs.
double GateUnitsScale(GateMetric metric);
// "points" (AUCs, BOP19 ARs) or "percent" (shares).
const char* GateUnitName(GateMetric metric);

// Overrides of the drop limits for one metric.
struct MetricLimits {
  std::optional<double> max_drop;             // for the ALL row
  std::optional<double> per_object_max_drop;  // for every other object row
};

// Overrides of the drop limit for one object row (any object name, "ALL" included).
struct ObjectLimits {
  std::optional<double> max_drop;                // every metric of this object
  std::map<GateMetric, double> metric_max_drop;  // one metric of this object (wins)
};

// An absolute floor: current value >= min, whatever the baseline says.
struct GateFloor {
  std::string method;  // empty: every checked method
  std::string object = kAllObjects;
  GateMetric metric = SummaryMetric::kAddsAuc;
  double min = 0.0;  // gate units
};

struct GateOptions {
  // Summary metrics and BOP19 ARs, in check order; a BOP19 AR named here must be in the
  // baseline's bop19 record (else unusable input).
  std::vector<GateMetric> metrics = {SummaryMetric::kAddsAuc, SummaryMetric::kAddAuc,
                                     SummaryMetric::kAddOrAddsAuc};
  std::vector<std::string> methods;  // empty: every method of the baseline
  std::vector<std::string> objects;  // empty: every object row of the baseline (ALL included)
  double max_drop = 0.5;             // allowed drop of the ALL row
  double per_object_max_drop = 2.0;  // allowed drop of each other object row
  std::map<GateMetric, MetricLimits> metric_limits;
  std::map<std::string, ObjectLimits> object_limits;
  std::vector<GateFloor> floors;
  // Warnings (never a failure): an improvement above this many points suggests the baseline is
  // stale (0 disables); a passing drop above this fraction of its limit is near the limit
  // (0 disables).
  double warn_improvement = 1.0;
  double warn_near_limit = 0.8;
  // Zero tolerance both ways on every summary number (counts, metrics, mean of objects, event
  // counts) of every checked method and object; `metrics` and the drop limits are not used
  // (floors still are).
  bool exact = false;
  // A changed instance count n between the files is unusable input unless this is set (then it
  // is reported as a note).
  bool allow_count_change = false;
  // Files evaluated with different symmetric sets are unusable input unless this is set; it is
  // valid only when nothing gated depends on the set: no add_or_adds_auc metric or floor, not
  // exact (gate/gate_conventions.h).
  bool allow_symmetric_change = false;
  // Paired bootstrap of current - baseline on the same units (eval/bootstrap.h, with the files'
  // bootstrap settings; docs/statistics.md). require_significance: a drop over its limit fails
  // only when the interval of the change excludes 0 (lies below it); otherwise it warns.
  // min_detectable: warn when half the width of the baseline value's own interval (about the
  // smallest drop the test set can tell from noise) exceeds the drop limit. Both need per-instance
  // records in both files.
  bool require_significance = false;
  bool min_detectable = false;
  // Family-wise error control over every significance test of one gate run (each drop check
  // with a paired interval): a drop is significant when its adjusted p-value is below
  // 1 - confidence (docs/statistics.md). Holm-Bonferroni by default.
  PCorrection correction = PCorrection::kHolm;
  // The BOP19 ARs: bop_max_drop, when set, also gates every BOP19 AR the baseline's record has
  // (as if named in `metrics`) and is their allowed drop on the ALL row; bop_per_object_max_drop
  // their allowed drop on the object rows. Each unset: max_drop / per_object_max_drop.
  std::optional<double> bop_max_drop;
  std::optional<double> bop_per_object_max_drop;
  bool Paired() const { return require_significance || min_detectable; }

  // False with `error` naming the field, its value and the rule, e.g.
  // "max_drop = -1: expected a finite number >= 0".
  bool Check(std::string* error) const;

  // The allowed drop (gate units) of `metric` on the `object` row. Most specific wins:
  // object_limits[object].metric_max_drop[metric], object_limits[object].max_drop,
  // metric_limits[metric].(max_drop for ALL | per_object_max_drop otherwise),
  // for a BOP19 AR bop_max_drop (ALL) / bop_per_object_max_drop (other objects),
  // max_drop (ALL) / per_object_max_drop (other objects).
  double DropLimit(const std::string& object, GateMetric metric) const;
};

// Reads a gate config (JSON, docs/ci-gates.md) on top of `options`: keys present in the file
// replace the corresponding fields. Throws InputError naming `source` and the key for unknown
// keys, wrong types, unknown metric names and values that fail GateOptions::Check.
GateOptions ReadGateConfig(std::istream& in, const std::string& source, GateOptions options = {});
GateOptions ReadGateConfig(const std::string& path, GateOptions options = {});

// Parses a `--floor` argument "[METHOD/][OBJECT:]METRIC>=MIN" (object defaults to ALL, method to
// every checked method). Throws UsageError explaining the syntax.
GateFloor ParseFloorSpec(const std::string& spec);

// Metric names as `--metric` and posebench.gate's `metrics` take them ("all" for every summary
// metric; the older spellings add, adds, ad-s too; ar, ar_vsd, ar_mssd, ar_mspd for the BOP19
// ARs, "bop19" for the four). UsageError beginning with `what` ("--metric") for an unknown name or
// an empty list.
std::vector<GateMetric> ParseGateMetricList(const std::vector<std::string>& names,
                                            const std::string& what);

// Settings given one at a time, over those of a config file (or the defaults): posebench gate's
// flags and posebench.gate's keyword arguments. What is set replaces the config's value; floors
// are added to the config's; a flag that is true switches its option on.
struct GateOverrides {
  std::optional<std::vector<GateMetric>> metrics;
  std::optional<std::vector<std::string>> methods;
  std::optional<std::vector<std::string>> objects;
  std::optional<double> max_drop;
  std::optional<double> per_object_max_drop;
  std::optional<double> bop_max_drop;
  std::optional<double> bop_per_object_max_drop;
  std::optional<double> warn_improvement;
  std::optional<double> warn_near_limit;
  std::vector<std::string> floors;  // ParseFloorSpec's syntax
  bool exact = false;
  bool allow_count_change = false;
  bool allow_symmetric_change = false;
  bool require_significance = false;
  bool min_detectable = false;
  std::optional<PCorrection> correction;
};
// `options` with the overrides applied; not checked (GateOptions::Check: the caller names the
// fields its own way).
GateOptions ApplyGateOverrides(GateOptions options, const GateOverrides& overrides);

}  // namespace posebench
