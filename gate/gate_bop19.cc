// The BOP19 Average Recall checks of the gate (gate/gate_checks.h): the same drops, limits,
// floors, exact mode and messages as the summary metrics, over a method's bop19 record.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "gate/gate_checks.h"

namespace posebench::gate_internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Bop19Record& RecordOf(const MethodResult& m, const std::string& source,
                            const std::string& why) {
  if (!m.bop19) {
    throw InputError(source, fmt::format("method '{}': bop19", m.name),
                     fmt::format("missing BOP19 scores ({}): expected a results file written by "
                                 "evaluate --metrics bop19",
                                 why));
  }
  return *m.bop19;
}

// The stored value (a fraction) of `metric` on the `object` row (ALL or a Bop19ObjectName);
// nullopt when the record lacks it. Per object, "ar" is the mean of the object's AR_VSD, AR_MSSD
// and AR_MSPD, in the order of the BOP AR (eval/bop19.cc ScoreBop19).
std::optional<double> Value(const Bop19Record& r, const std::string& object, BopArMetric metric) {
  const Bop19Scores& s = r.scores;
  if (metric == BopArMetric::kAr) {
    if (object == kAllObjects) return s.average_recall;
    if (!s.average_recall) return std::nullopt;
    double sum = 0.0;
    for (BopArMetric m : {BopArMetric::kArVsd, BopArMetric::kArMssd, BopArMetric::kArMspd}) {
      const std::optional<double> v = Value(r, object, m);
      if (!v) return std::nullopt;
      sum += *v;
    }
    return sum / 3.0;
  }
  const Bop19MetricScore* m = s.Find(Bop19ScoreName(metric));
  if (m == nullptr) return std::nullopt;
  if (object == kAllObjects) return m->average_recall;
  for (const auto& [obj_id, ar] : m->object_average_recall) {
    if (Bop19ObjectName(obj_id, r.dataset) == object) return ar;
  }
  return std::nullopt;
}

// The valid instances (targets) of the row: the same for every metric of one evaluation.
std::optional<int> Targets(const Bop19Record& r, const std::string& object) {
  const Bop19Scores& s = r.scores;
  if (s.metrics.empty()) return std::nullopt;
  const Bop19MetricScore& m = s.metrics.front();
  if (object == kAllObjects) return m.targets;
  for (const auto& [obj_id, n] : m.object_targets) {
    if (Bop19ObjectName(obj_id, r.dataset) == object) return n;
  }
  return std::nullopt;
}

// ALL, then every object of the record (obj_id order).
std::vector<std::string> RecordObjects(const Bop19Record& r) {
  const Bop19Scores& s = r.scores;
  std::vector<std::string> out = {kAllObjects};
  std::vector<int> ids;
  for (const Bop19MetricScore& m : s.metrics) {
    for (const auto& [obj_id, ar] : m.object_average_recall) ids.push_back(obj_id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  for (const int id : ids) out.push_back(Bop19ObjectName(id, r.dataset));
  return out;
}

std::string Where(const std::string& method, const std::string& object, BopArMetric metric) {
  return fmt::format("method '{}': bop19 {} of object '{}'", method, BopArMetricName(metric),
                     object);
}

void SameConventions(const Bop19Record& b, const Bop19Record& c, const std::string& method,
                     const std::string& baseline_source, const std::string& current_source) {
  // Files that predate Bop19Record::dataset were all ycbv.
  const auto dataset = [](const Bop19Record& r) { return r.dataset.empty() ? "ycbv" : r.dataset; };
  if (dataset(b) != dataset(c)) {
    throw InputError(current_source, fmt::format("method '{}': bop19.dataset", method),
                     fmt::format("expected '{}' as in {}, got '{}': the files score different "
                                 "BOP datasets",
                                 dataset(b), baseline_source, dataset(c)));
  }
  for (const auto& [field, bv, cv] :
       {std::tuple{"image_width", b.image_width, c.image_width},
        std::tuple{"max_sym_disc_step", b.max_sym_disc_step, c.max_sym_disc_step}}) {
    if (bv != cv) {
      throw InputError(current_source, fmt::format("method '{}': bop19.{}", method, field),
                       fmt::format("expected {} as in {}, got {}: the BOP19 scores were computed "
                                   "under different conventions",
                                   bv, baseline_source, cv));
    }
  }
}

void ExactChecks(const MethodResult& base, const MethodResult& cur, const GateOptions& options,
                 std::set<std::string>& checked_objects, GateResult& result) {
  if (!base.bop19 && !cur.bop19) return;
  if (!base.bop19 || !cur.bop19) {
    result.checks.push_back(ExactCheck(base.name, kAllObjects, "bop19", "count",
                                       base.bop19 ? 1.0 : kNaN, cur.bop19 ? 1.0 : kNaN));
    return;
  }
  const Bop19Record& b = *base.bop19;
  const Bop19Record& c = *cur.bop19;
  result.checks.push_back(ExactCheck(base.name, kAllObjects, "bop19_images", "count",
                                     static_cast<double>(b.scores.images),
                                     static_cast<double>(c.scores.images)));
  std::vector<std::string> objects = options.objects;
  if (objects.empty()) {
    objects = RecordObjects(b);
    for (const std::string& o : RecordObjects(c)) {
      if (std::find(objects.begin(), objects.end(), o) == objects.end()) objects.push_back(o);
    }
  }
  for (const std::string& object : objects) {
    checked_objects.insert(object);
    const std::optional<int> bt = Targets(b, object);
    const std::optional<int> ct = Targets(c, object);
    if (bt || ct) {
      result.checks.push_back(ExactCheck(base.name, object, "bop19_targets", "count",
                                         bt ? *bt : kNaN, ct ? *ct : kNaN));
    }
    for (BopArMetric metric : AllBopArMetrics()) {
      const std::optional<double> bv = Value(b, object, metric);
      const std::optional<double> cv = Value(c, object, metric);
      if (!bv && !cv) continue;
      result.checks.push_back(ExactCheck(base.name, object, BopArMetricName(metric), "points",
                                         bv ? *bv : kNaN, cv ? *cv : kNaN, 100.0));
    }
  }
}

}  // namespace

void AddBop19MethodChecks(const MethodResult& base, const MethodResult& cur,
                          const GateOptions& options, const std::string& baseline_source,
                          const std::string& current_source, std::set<std::string>& checked_objects,
                          GateResult& result, int& untested) {
  if (options.exact) {
    ExactChecks(base, cur, options, checked_objects, result);
    return;
  }
  std::vector<BopArMetric> named;
  for (GateMetric m : options.metrics) {
    if (m.IsBop()) named.push_back(m.bop());
  }
  if (named.empty() && !options.bop_max_drop) return;
  const std::string why =
      named.empty() ? "bop_max_drop gates them"
                    : fmt::format("the metrics to gate include {}", BopArMetricName(named.front()));
  const Bop19Record& b = RecordOf(base, baseline_source, why);
  const Bop19Record& c = RecordOf(cur, current_source, why);
  SameConventions(b, c, base.name, baseline_source, current_source);
  std::vector<BopArMetric> gated = named;
  if (options.bop_max_drop) {  // every AR the baseline has
    for (BopArMetric m : AllBopArMetrics()) {
      if (Value(b, kAllObjects, m) && std::find(gated.begin(), gated.end(), m) == gated.end()) {
        gated.push_back(m);
      }
    }
  }
  const std::vector<std::string> objects =
      options.objects.empty() ? RecordObjects(b) : options.objects;
  for (const std::string& object : objects) {
    checked_objects.insert(object);
    const std::optional<int> bt = Targets(b, object);
    const std::optional<int> ct = Targets(c, object);
    if (bt && ct && *bt != *ct) {
      if (!options.allow_count_change) {
        throw InputError(
            current_source,
            fmt::format("method '{}': bop19 targets of object '{}'", base.name, object),
            fmt::format("expected {} valid instances as in {}, got {}: the files were "
                        "scored on different targets (pass --allow-count-change to "
                        "gate anyway)",
                        *bt, baseline_source, *ct));
      }
      result.notes.push_back(fmt::format(
          "method '{}', object '{}': BOP19 targets changed from {} (baseline) to {} (current) "
          "(allowed by --allow-count-change)",
          base.name, object, *bt, *ct));
    }
    for (BopArMetric metric : gated) {
      const std::optional<double> bv = Value(b, object, metric);
      if (!bv) {
        const bool asked = !options.objects.empty() ||
                           std::find(named.begin(), named.end(), metric) != named.end();
        if (!asked) continue;  // an AR bop_max_drop found on ALL but the object row lacks
        throw InputError(baseline_source, Where(base.name, object, metric),
                         fmt::format("missing (it is named by the {} to gate)",
                                     options.objects.empty() ? "metrics" : "objects"));
      }
      const std::optional<double> cv = Value(c, object, metric);
      if (!cv) {
        throw InputError(current_source, Where(base.name, object, metric),
                         "missing (the baseline has it, so it must be gated)");
      }
      GateCheck check = DropCheck(options, base.name, object, metric, *bv, *cv);
      if (options.Paired()) {
        ++untested;
        if (check.verdict == GateVerdict::kFail && options.require_significance) {
          check.reason += " (no significance test: BOP19 scores have no per-instance intervals)";
        }
      }
      result.checks.push_back(std::move(check));
    }
  }
}

GateCheck Bop19FloorCheck(const MethodResult* base, const MethodResult& cur, const GateFloor& floor,
                          const std::string& current_source) {
  const BopArMetric metric = floor.metric.bop();
  const Bop19Record& c = RecordOf(cur, current_source, "a floor names a BOP19 AR");
  const std::optional<double> cv = Value(c, floor.object, metric);
  if (!cv) {
    throw InputError(current_source, Where(cur.name, floor.object, metric),
                     "missing (a floor names it)");
  }
  double baseline = kNaN;
  if (base != nullptr && base->bop19) {
    if (const std::optional<double> bv = Value(*base->bop19, floor.object, metric)) {
      baseline = 100.0 * *bv;
    }
  }
  return FloorCheck(cur.name, floor.object, metric, baseline, 100.0 * *cv, floor.min);
}

}  // namespace posebench::gate_internal
