#include "gate/gate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "gate/gate_checks.h"
#include "gate/gate_conventions.h"
#include "gate/gate_significance.h"

namespace posebench {
namespace {

using gate_internal::DropCheck;
using gate_internal::ExactCheck;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::vector<std::string> MethodNames(const ResultsFile& f) {
  std::vector<std::string> out;
  for (const MethodResult& m : f.methods) out.push_back(m.name);
  return out;
}

// Object rows with ALL first, then the map's (alphabetical) order.
std::vector<std::string> ObjectNames(const Summary& s) {
  std::vector<std::string> out;
  if (s.rows.count(kAllObjects) != 0) out.push_back(kAllObjects);
  for (const auto& [name, row] : s.rows) {
    if (name != kAllObjects) out.push_back(name);
  }
  return out;
}

void CheckSchema(const ResultsFile& f, const std::string& source) {
  if (f.schema != kResultsSchema && f.schema != kResultsSchemaV1) {
    throw InputError(
        source, "field 'schema'",
        fmt::format("expected '{}' or '{}', got '{}'", kResultsSchema, kResultsSchemaV1, f.schema));
  }
}

std::string Points(double v) { return fmt::format("{:.3f}", v); }

// Which file has intervals: never mixed silently (docs/ci-gates.md#significance).
void NoteIntervals(const ResultsFile& baseline, const ResultsFile& current,
                   const GateOptions& options, const std::string& baseline_source,
                   const std::string& current_source, std::vector<std::string>& notes) {
  const bool b = baseline.options.bootstrap.Enabled();
  const bool c = current.options.bootstrap.Enabled();
  if (b && c) return;
  const std::string uses =
      options.Paired() ? fmt::format("the paired test resamples both files with {}",
                                     BootstrapSettingsText(PairedBootstrapSettings(
                                         baseline, current, baseline_source, current_source)))
                       : "the gate compares the values alone";
  if (!b && !c) {
    notes.push_back(
        fmt::format("neither file has intervals (both evaluated with --bootstrap 0): {}{}", uses,
                    options.Paired() ? " (the defaults)" : ""));
    return;
  }
  notes.push_back(
      fmt::format("only the {} file has intervals ({} was evaluated with --bootstrap 0): {}; its "
                  "intervals are not compared with the other file's",
                  b ? "baseline" : "current", b ? current_source : baseline_source, uses));
}

class GateRunner {
 public:
  GateRunner(const ResultsFile& baseline, const ResultsFile& current, const GateOptions& options,
             GateResult* result)
      : baseline_(baseline), current_(current), options_(options), result_(*result) {}

  void Run() {
    const std::vector<std::string> methods =
        options_.methods.empty() ? MethodNames(baseline_) : options_.methods;
    if (methods.empty()) {
      throw InputError(result_.baseline_source, "field 'methods'",
                       "expected at least one method to gate against");
    }
    for (const std::string& name : methods) CheckMethod(name);
    ReportExtraMethods(methods);
    ReportUnusedObjectLimits();
    for (const GateFloor& floor : options_.floors) CheckFloor(floor, methods);
  }

 private:
  const MethodResult& FindMethod(const ResultsFile& f, const std::string& source,
                                 const std::string& name) const {
    const MethodResult* m = f.FindMethod(name);
    if (m == nullptr) {
      throw InputError(source, fmt::format("method '{}'", name),
                       fmt::format("missing (the file has: {}{}; PATH:OLD=NEW renames a method "
                                   "on load)",
                                   JoinNames(MethodNames(f)), DidYouMean(name, MethodNames(f))));
    }
    return *m;
  }

  const SummaryRow& FindRow(const MethodResult& m, const std::string& source,
                            const std::string& object, const char* why) const {
    const auto it = m.summary.rows.find(object);
    if (it == m.summary.rows.end()) {
      std::vector<std::string> rows;
      for (const auto& [name, row] : m.summary.rows) rows.push_back(name);
      throw InputError(source, fmt::format("method '{}': summary row '{}'", m.name, object),
                       fmt::format("missing ({}{})", why, DidYouMean(object, rows)));
    }
    return it->second;
  }

  double Finite(double v, const std::string& source, const std::string& method,
                const std::string& object, SummaryMetric metric) const {
    if (!std::isfinite(v)) {
      throw InputError(
          source,
          fmt::format("method '{}': summary.{}.{}", method, object, SummaryMetricName(metric)),
          fmt::format("expected a finite number, got {}", v));
    }
    return v;
  }

  void CheckMethod(const std::string& name) {
    const MethodResult& base = FindMethod(baseline_, result_.baseline_source, name);
    const MethodResult& cur = FindMethod(current_, result_.current_source, name);
    const std::vector<std::string> objects =
        options_.objects.empty() ? ObjectNames(base.summary) : options_.objects;
    // Only BOP19 ARs gated: the summary rows are not read.
    const bool summary_gated =
        options_.exact || std::any_of(options_.metrics.begin(), options_.metrics.end(),
                                      [](GateMetric m) { return !m.IsBop(); });
    for (const std::string& object : summary_gated ? objects : std::vector<std::string>{}) {
      checked_objects_.insert(object);
      const SummaryRow& b =
          FindRow(base, result_.baseline_source, object, "it is named by the objects to gate");
      const SummaryRow& c =
          FindRow(cur, result_.current_source, object, "the baseline has it, so it must be gated");
      if (options_.exact) {
        CompareExactRow(name, object, b, c);
        continue;
      }
      if (b.n != c.n) CountChanged(name, object, b.n, c.n);
      const PairedRowComparison* paired = options_.Paired() ? Paired(base, cur, object) : nullptr;
      for (GateMetric metric : options_.metrics) {
        if (!metric.IsBop()) CheckDrop(name, object, b, c, metric.summary(), paired);
      }
    }
    if (options_.exact) {
      if (options_.objects.empty()) ExtraRowsFail(base, cur);
      CompareExactMethodTotals(base, cur);
    } else if (summary_gated) {
      ReportExtraRows(base, cur, objects);
    }
    gate_internal::AddBop19MethodChecks(base, cur, options_, result_.baseline_source,
                                        result_.current_source, checked_objects_, result_,
                                        bop_untested_);
  }

  void CountChanged(const std::string& method, const std::string& object, int64_t b, int64_t c) {
    const std::string what = fmt::format(
        "method '{}', object '{}': instance count n changed from {} (baseline) to {} (current)",
        method, object, b, c);
    if (!options_.allow_count_change) {
      throw InputError(result_.current_source,
                       fmt::format("method '{}': summary.{}.n", method, object),
                       fmt::format("expected n = {} as in {}, got {}: the files were evaluated "
                                   "on different ground truth (pass --allow-count-change to "
                                   "gate anyway)",
                                   b, result_.baseline_source, c));
    }
    result_.notes.push_back(what + " (allowed by --allow-count-change)");
  }

  // The paired bootstrap of current - baseline of `object`, computed once per method.
  const PairedRowComparison* Paired(const MethodResult& base, const MethodResult& cur,
                                    const std::string& object) {
    if (paired_method_ != base.name) {
      for (const auto& [m, source] :
           {std::pair{&base, &result_.baseline_source}, std::pair{&cur, &result_.current_source}}) {
        RequireInstances(*m, *source, "--require-significance and --min-detectable resample");
      }
      SummaryOptions summary = baseline_.options;
      summary.bootstrap = PairedBootstrapSettings(baseline_, current_, result_.baseline_source,
                                                  result_.current_source);
      paired_rows_ = ComparePaired(cur.instances, base.instances, summary, result_.baseline_source);
      paired_method_ = base.name;
      paired_settings_ = summary.bootstrap;
    }
    for (const PairedRowComparison& row : paired_rows_) {
      if (row.object == object) return &row;
    }
    return nullptr;
  }

  // Under GateOptions::Paired(): the interval and p-value of the change. The verdict under
  // --require-significance waits for the whole family of tests (ApplySignificance).
  void ApplyPaired(const PairedRowComparison& paired, SummaryMetric metric, double scale,
                   GateCheck& check) {
    const auto it = paired.metrics.find(metric);
    if (it == paired.metrics.end()) return;
    const PairedResult& r = it->second;
    check.units = paired.units;
    if (paired.too_few_units) {
      ++too_few_rows_;
      if (check.verdict == GateVerdict::kFail && options_.require_significance) {
        check.reason += fmt::format(" (no significance test: n/a ({} units, fewer than {}))",
                                    paired.units, paired_settings_.min_units);
      }
      return;
    }
    check.ci_lo = r.ci.lo * scale;
    check.ci_hi = r.ci.hi * scale;
    check.p_value = r.p_value;
    if (!options_.min_detectable || check.verdict != GateVerdict::kOk) return;
    // The noise of the paired change: half the width of its own interval (the same instances,
    // so the two methods' shared difficulty cancels), not of the baseline value's interval.
    const double detectable = 0.5 * (check.ci_hi - check.ci_lo);
    if (detectable > check.limit) {
      check.verdict = GateVerdict::kWarn;
      check.reason = fmt::format(
          "the test set cannot detect a drop of the limit {}: the paired change's {:g} % "
          "interval is +-{} wide, so only drops above about {} can be told from noise (raise "
          "the limit to at least {}, or evaluate on more units)",
          Points(check.limit), 100.0 * paired_settings_.confidence, Points(detectable),
          Points(detectable), Points(detectable));
    }
  }

 public:
  // Holm (or the chosen correction) over every tested drop check of the run (gate_significance.h).
  void ApplySignificance() {
    ApplyGateSignificance(options_, paired_settings_, too_few_rows_, &result_);
  }

 private:
  void CheckDrop(const std::string& method, const std::string& object, const SummaryRow& b,
                 const SummaryRow& c, SummaryMetric metric, const PairedRowComparison* paired) {
    GateCheck check = DropCheck(
        options_, method, object, metric,
        Finite(StoredMetricValue(b, metric), result_.baseline_source, method, object, metric),
        Finite(StoredMetricValue(c, metric), result_.current_source, method, object, metric));
    if (paired != nullptr) ApplyPaired(*paired, metric, GateUnitsScale(metric), check);
    result_.checks.push_back(std::move(check));
  }

  void AddExact(const std::string& method, const std::string& object, const std::string& quantity,
                const std::string& unit, double b, double c, double scale = 1.0) {
    result_.checks.push_back(ExactCheck(method, object, quantity, unit, b, c, scale));
  }

  void CompareExactRow(const std::string& method, const std::string& object, const SummaryRow& b,
                       const SummaryRow& c) {
    auto d = [](int64_t v) { return static_cast<double>(v); };
    AddExact(method, object, "n", "count", d(b.n), d(c.n));
    AddExact(method, object, "misses", "count", d(b.misses), d(c.misses));
    AddExact(method, object, "invalid", "count", d(b.invalid), d(c.invalid));
    for (SummaryMetric metric : GateMetrics()) {
      AddExact(method, object, SummaryMetricName(metric), GateUnitName(metric),
               StoredMetricValue(b, metric), StoredMetricValue(c, metric), GateUnitsScale(metric));
    }
  }

  void ExtraRowsFail(const MethodResult& base, const MethodResult& cur) {
    for (const std::string& object : ObjectNames(cur.summary)) {
      if (base.summary.rows.count(object) == 0) {
        AddExact(base.name, object, "n", "count", kNaN,
                 static_cast<double>(cur.summary.rows.at(object).n));
      }
    }
  }

  void CompareExactMethodTotals(const MethodResult& base, const MethodResult& cur) {
    const MeanOfObjects& bm = base.summary.mean_of_objects;
    const MeanOfObjects& cm = cur.summary.mean_of_objects;
    const std::string& name = base.name;
    AddExact(name, "mean_of_objects", "objects", "count", bm.objects, cm.objects);
    AddExact(name, "mean_of_objects", "add_auc", "points", bm.add_auc, cm.add_auc);
    AddExact(name, "mean_of_objects", "adds_auc", "points", bm.adds_auc, cm.adds_auc);
    AddExact(name, "mean_of_objects", "add_or_adds_auc", "points", bm.add_or_adds_auc,
             cm.add_or_adds_auc);
    const MethodEvents& be = base.events;
    const MethodEvents& ce = cur.events;
    auto d = [](int64_t v) { return static_cast<double>(v); };
    AddExact(name, "events", "estimates", "count", d(be.estimates), d(ce.estimates));
    AddExact(name, "events", "duplicates", "count", d(be.duplicates), d(ce.duplicates));
    AddExact(name, "events", "ignored_estimates", "count", d(be.ignored_estimates),
             d(ce.ignored_estimates));
    AddExact(name, "events", "invalid_estimates", "count", d(be.invalid_estimates),
             d(ce.invalid_estimates));
    AddExact(name, "events", "missing_frames", "count", d(be.missing_frames), d(ce.missing_frames));
  }

  void ReportExtraRows(const MethodResult& base, const MethodResult& cur,
                       const std::vector<std::string>& checked) {
    for (const std::string& object : ObjectNames(cur.summary)) {
      if (std::find(checked.begin(), checked.end(), object) != checked.end()) continue;
      if (base.summary.rows.count(object) == 0) {
        result_.notes.push_back(fmt::format(
            "method '{}': object '{}' is in the current file but not in the baseline: not gated",
            cur.name, object));
      }
    }
  }

  void ReportExtraMethods(const std::vector<std::string>& checked) {
    for (const MethodResult& m : current_.methods) {
      if (std::find(checked.begin(), checked.end(), m.name) != checked.end()) continue;
      if (baseline_.FindMethod(m.name) != nullptr) continue;  // deselected by --methods
      if (options_.exact && options_.methods.empty()) {
        AddExact(m.name, kAllObjects, "method", "count", kNaN, 1.0);
      } else {
        result_.notes.push_back(fmt::format(
            "method '{}' is in the current file but not in the baseline: not gated", m.name));
      }
    }
  }

  void ReportUnusedObjectLimits() {
    if (options_.exact) return;
    for (const auto& [object, limits] : options_.object_limits) {
      if (checked_objects_.count(object) == 0) {
        result_.notes.push_back(fmt::format(
            "object_limits names '{}', which is not among the gated objects: unused", object));
      }
    }
  }

  void CheckFloor(const GateFloor& floor, const std::vector<std::string>& methods) {
    const std::vector<std::string> floor_methods =
        floor.method.empty() ? methods : std::vector<std::string>{floor.method};
    for (const std::string& name : floor_methods) {
      const MethodResult& cur = FindMethod(current_, result_.current_source, name);
      const MethodResult* base = baseline_.FindMethod(name);
      if (floor.metric.IsBop()) {
        result_.checks.push_back(
            gate_internal::Bop19FloorCheck(base, cur, floor, result_.current_source));
        continue;
      }
      const SummaryMetric metric = floor.metric.summary();
      const SummaryRow& c = FindRow(cur, result_.current_source, floor.object, "a floor names it");
      const double scale = GateUnitsScale(metric);
      double baseline = kNaN;
      if (base != nullptr) {
        const auto it = base->summary.rows.find(floor.object);
        if (it != base->summary.rows.end())
          baseline = StoredMetricValue(it->second, metric) * scale;
      }
      result_.checks.push_back(gate_internal::FloorCheck(
          name, floor.object, metric, baseline,
          Finite(StoredMetricValue(c, metric), result_.current_source, name, floor.object, metric) *
              scale,
          floor.min));
    }
  }

  const ResultsFile& baseline_;
  const ResultsFile& current_;
  const GateOptions& options_;
  GateResult& result_;
  std::set<std::string> checked_objects_;
  std::string paired_method_;
  std::vector<PairedRowComparison> paired_rows_;
  BootstrapOptions paired_settings_;
  int too_few_rows_ = 0;
  int bop_untested_ = 0;  // BOP19 drop checks under Paired(): no paired test exists for them

 public:
  int bop_untested() const { return bop_untested_; }
};

}  // namespace

const char* GateCheckKindName(GateCheckKind kind) {
  switch (kind) {
    case GateCheckKind::kDrop:
      return "drop";
    case GateCheckKind::kFloor:
      return "floor";
    case GateCheckKind::kExact:
      return "exact";
  }
  return "?";
}

const char* GateVerdictName(GateVerdict verdict) {
  switch (verdict) {
    case GateVerdict::kFail:
      return "FAIL";
    case GateVerdict::kWarn:
      return "warn";
    case GateVerdict::kOk:
      return "ok";
  }
  return "?";
}

int GateResult::Count(GateVerdict verdict) const {
  return static_cast<int>(
      std::count_if(checks.begin(), checks.end(),
                    [verdict](const GateCheck& c) { return c.verdict == verdict; }));
}

std::vector<const GateCheck*> GateResult::Ordered() const {
  std::vector<const GateCheck*> out;
  for (const GateCheck& c : checks) out.push_back(&c);
  std::stable_sort(out.begin(), out.end(), [](const GateCheck* a, const GateCheck* b) {
    return static_cast<int>(a->verdict) < static_cast<int>(b->verdict);
  });
  return out;
}

GateResult RunGate(const ResultsFile& baseline, const ResultsFile& current,
                   const GateOptions& options, const std::string& baseline_source,
                   const std::string& current_source) {
  std::string error;
  if (!options.Check(&error)) throw UsageError("gate options: " + error);
  CheckSchema(baseline, baseline_source);
  CheckSchema(current, current_source);
  GateResult result;
  result.baseline_source = baseline_source;
  result.current_source = current_source;
  result.options = options;
  std::vector<std::string> methods = options.methods;
  if (methods.empty()) {
    for (const MethodResult& m : baseline.methods) methods.push_back(m.name);
  }
  NoteIntervals(baseline, current, options, baseline_source, current_source, result.headline_notes);
  result.notes = result.headline_notes;
  CheckSameConventions(baseline, current, options, methods, baseline_source, current_source,
                       &result.notes);
  GateRunner runner(baseline, current, options, &result);
  runner.Run();
  runner.ApplySignificance();
  if (runner.bop_untested() > 0) {
    result.notes.push_back(fmt::format(
        "{} BOP19 checks have no significance test (the bop19 record holds no per-instance "
        "intervals): their drops are judged by the limit alone",
        runner.bop_untested()));
  }
  return result;
}

}  // namespace posebench
