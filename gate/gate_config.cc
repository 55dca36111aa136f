#include "gate/gate_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_fields.h"
#include "core/json_input.h"
#include "core/text.h"

namespace posebench {
namespace {

using nlohmann::json;

constexpr const char* kConfigSchema = "posebench.gate-config/1";

bool IsNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

// The gate's own field types over the one JSON field reader (core/json_fields.h).
double NonNegative(const JsonFieldReader& r, const json& v, const std::string& path) {
  if (!v.is_number() || !IsNonNegative(v.get<double>())) r.Expected(path, "a number >= 0", v);
  return v.get<double>();
}

// "add_auc, adds_auc, add_or_adds_auc, add_lt_2cm, adds_lt_2cm or one of the BOP19 ARs ar,
// ar_vsd, ar_mssd, ar_mspd".
std::string GateMetricNames() {
  std::string names;
  for (SummaryMetric m : GateMetrics()) names += std::string(SummaryMetricName(m)) + ", ";
  names += "or a BOP19 AR: ";
  const std::vector<BopArMetric>& bop = AllBopArMetrics();
  for (size_t i = 0; i < bop.size(); ++i) {
    names += (i == 0 ? "" : ", ") + std::string(BopArMetricName(bop[i]));
  }
  return names;
}

GateMetric Metric(const JsonFieldReader& r, const std::string& name, const std::string& path) {
  const std::optional<GateMetric> m = ParseGateMetric(name);
  if (!m) r.Fail(path, fmt::format("unknown metric '{}' (expected {})", name, GateMetricNames()));
  return *m;
}

std::string FormatLimit(const char* field, double v) {
  return fmt::format("{} = {}: expected a finite number >= 0", field, v);
}

}  // namespace

const char* BopArMetricName(BopArMetric metric) {
  switch (metric) {
    case BopArMetric::kAr:
      return "ar";
    case BopArMetric::kArVsd:
      return "ar_vsd";
    case BopArMetric::kArMssd:
      return "ar_mssd";
    case BopArMetric::kArMspd:
      return "ar_mspd";
  }
  return "?";
}

const char* Bop19ScoreName(BopArMetric metric) {
  switch (metric) {
    case BopArMetric::kAr:
      return nullptr;
    case BopArMetric::kArVsd:
      return "vsd";
    case BopArMetric::kArMssd:
      return "mssd";
    case BopArMetric::kArMspd:
      return "mspd";
  }
  return nullptr;
}

const std::vector<BopArMetric>& AllBopArMetrics() {
  static const std::vector<BopArMetric> all = {BopArMetric::kAr, BopArMetric::kArVsd,
                                               BopArMetric::kArMssd, BopArMetric::kArMspd};
  return all;
}

SummaryMetric GateMetric::summary() const {
  POSEBENCH_CHECK_MSG(!is_bop_, BopArMetricName(bop_));
  return summary_;
}

BopArMetric GateMetric::bop() const {
  POSEBENCH_CHECK_MSG(is_bop_, SummaryMetricName(summary_));
  return bop_;
}

std::string GateMetricName(GateMetric metric) {
  return metric.IsBop() ? BopArMetricName(metric.bop()) : SummaryMetricName(metric.summary());
}

// The one parse of summary metric names (eval/summary.h: canonical names and the older
// spellings add, adds, ad-s, ...), then the gate's subset; or a BOP19 AR.
std::optional<GateMetric> ParseGateMetric(std::string_view name) {
  std::string key;
  for (const char ch : name) {
    key += ch == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  }
  for (BopArMetric m : AllBopArMetrics()) {
    if (key == BopArMetricName(m)) return GateMetric(m);
  }
  const std::optional<SummaryMetric> metric = ParseSummaryMetric(name);
  if (!metric || !IsGateMetric(*metric)) return std::nullopt;
  return GateMetric(*metric);
}

const std::vector<SummaryMetric>& GateMetrics() {
  static const std::vector<SummaryMetric> gated = [] {
    std::vector<SummaryMetric> out;
    for (SummaryMetric m : AllSummaryMetrics()) {
      if (IsGateMetric(m)) out.push_back(m);
    }
    return out;
  }();
  return gated;
}

bool IsGateMetric(SummaryMetric metric) {
  switch (metric) {
    case SummaryMetric::kAddAuc:
    case SummaryMetric::kAddsAuc:
    case SummaryMetric::kAddOrAddsAuc:
    case SummaryMetric::kAddLt2cm:
    case SummaryMetric::kAddsLt2cm:
      return true;
    case SummaryMetric::kAddOrAddsLt01d:  // unknown without the objects' diameters
      return false;
  }
  return false;
}

bool IsGateMetric(GateMetric metric) { return metric.IsBop() || IsGateMetric(metric.summary()); }

double StoredMetricValue(const SummaryRow& row, SummaryMetric metric) {
  POSEBENCH_CHECK_MSG(IsGateMetric(metric), SummaryMetricName(metric));
  return *SummaryMetricValue(row, metric);
}

bool DependsOnSymmetricSet(GateMetric metric) {
  return !metric.IsBop() && (metric.summary() == SummaryMetric::kAddOrAddsAuc ||
                             metric.summary() == SummaryMetric::kAddOrAddsLt01d);
}

double GateUnitsScale(GateMetric metric) {
  return !metric.IsBop() && IsAucMetric(metric.summary()) ? 1.0 : 100.0;
}

const char* GateUnitName(GateMetric metric) {
  return !metric.IsBop() && !IsAucMetric(metric.summary()) ? "percent" : "points";
}

bool GateOptions::Check(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!exact && metrics.empty()) return fail("metrics: expected at least one metric, got none");
  if (bop_max_drop && !IsNonNegative(*bop_max_drop)) {
    return fail(FormatLimit("bop_max_drop", *bop_max_drop));
  }
  if (bop_per_object_max_drop && !IsNonNegative(*bop_per_object_max_drop)) {
    return fail(FormatLimit("bop_per_object_max_drop", *bop_per_object_max_drop));
  }
  // The summary metrics a results file may lack (add_or_adds_lt_01d) are not gated.
  const auto not_gated = [&fail](const std::string& field, GateMetric metric) {
    return fail(fmt::format("{} = {}: expected a gate metric ({})", field, GateMetricName(metric),
                            GateMetricNames()));
  };
  for (GateMetric m : metrics) {
    if (!IsGateMetric(m)) return not_gated("metrics", m);
  }
  for (const auto& [metric, limits] : metric_limits) {
    if (!IsGateMetric(metric)) return not_gated("metric_limits", metric);
  }
  for (const auto& [object, limits] : object_limits) {
    for (const auto& [metric, v] : limits.metric_max_drop) {
      if (!IsGateMetric(metric)) {
        return not_gated("object_limits." + object + ".metric_max_drop", metric);
      }
    }
  }
  for (size_t i = 0; i < floors.size(); ++i) {
    if (!IsGateMetric(floors[i].metric)) {
      return not_gated(fmt::format("floors[{}].metric", i), floors[i].metric);
    }
  }
  if (exact && Paired()) {
    return fail(fmt::format(
        "{} = true: cannot be combined with exact (zero tolerance has no noise to test)",
        require_significance ? "require_significance" : "min_detectable"));
  }
  if (!IsNonNegative(max_drop)) return fail(FormatLimit("max_drop", max_drop));
  if (!IsNonNegative(per_object_max_drop)) {
    return fail(FormatLimit("per_object_max_drop", per_object_max_drop));
  }
  for (const auto& [metric, limits] : metric_limits) {
    const std::string name = GateMetricName(metric);
    if (limits.max_drop && !IsNonNegative(*limits.max_drop)) {
      return fail(FormatLimit(("metric_limits." + name + ".max_drop").c_str(), *limits.max_drop));
    }
    if (limits.per_object_max_drop && !IsNonNegative(*limits.per_object_max_drop)) {
      return fail(FormatLimit(("metric_limits." + name + ".per_object_max_drop").c_str(),
                              *limits.per_object_max_drop));
    }
  }
  for (const auto& [object, limits] : object_limits) {
    if (limits.max_drop && !IsNonNegative(*limits.max_drop)) {
      return fail(FormatLimit(("object_limits." + object + ".max_drop").c_str(), *limits.max_drop));
    }
    for (const auto& [metric, v] : limits.metric_max_drop) {
      if (!IsNonNegative(v)) {
        return fail(FormatLimit(
            ("object_limits." + object + ".metric_max_drop." + GateMetricName(metric)).c_str(), v));
      }
    }
  }
  for (size_t i = 0; i < floors.size(); ++i) {
    if (!std::isfinite(floors[i].min)) {
      return fail(fmt::format("floors[{}].min = {}: expected a finite number", i, floors[i].min));
    }
    if (floors[i].object.empty())
      return fail(fmt::format("floors[{}].object: expected an object name, got none", i));
  }
  if (!IsNonNegative(warn_improvement)) {
    return fail(FormatLimit("warn_improvement", warn_improvement));
  }
  if (allow_symmetric_change) {
    const bool adds_or_add_gated =
        exact || std::any_of(metrics.begin(), metrics.end(), DependsOnSymmetricSet) ||
        std::any_of(floors.begin(), floors.end(),
                    [](const GateFloor& f) { return DependsOnSymmetricSet(f.metric); });
    if (adds_or_add_gated) {
      return fail(
          "allow_symmetric_change: expected gates on ADD and ADD-S only, but ADD(-S) "
          "(add_or_adds_auc, which depends on the symmetric set) is gated: gate e.g. the metrics "
          "add_auc,adds_auc, without exact mode or add_or_adds_auc floors");
    }
  }
  if (!(warn_near_limit >= 0.0 && warn_near_limit <= 1.0)) {
    return fail(fmt::format("warn_near_limit = {}: expected a value in [0, 1]", warn_near_limit));
  }
  return true;
}

double GateOptions::DropLimit(const std::string& object, GateMetric metric) const {
  const auto o = object_limits.find(object);
  if (o != object_limits.end()) {
    const auto m = o->second.metric_max_drop.find(metric);
    if (m != o->second.metric_max_drop.end()) return m->second;
    if (o->second.max_drop) return *o->second.max_drop;
  }
  const bool all = object == kAllObjects;
  const auto ml = metric_limits.find(metric);
  if (ml != metric_limits.end()) {
    const std::optional<double>& v = all ? ml->second.max_drop : ml->second.per_object_max_drop;
    if (v) return *v;
  }
  if (metric.IsBop()) {
    const std::optional<double>& v = all ? bop_max_drop : bop_per_object_max_drop;
    if (v) return *v;
  }
  return all ? max_drop : per_object_max_drop;
}

GateOptions ReadGateConfig(std::istream& in, const std::string& source, GateOptions options) {
  const json root = ReadJsonStrict(in, source);
  const JsonFieldReader r(source);
  if (!root.is_object()) throw InputError(source, "", "expected a JSON object at the top level");
  r.OnlyFields(root, "",
               {"schema",
                "comment",
                "metrics",
                "methods",
                "objects",
                "max_drop",
                "per_object_max_drop",
                "bop_max_drop",
                "bop_per_object_max_drop",
                "metric_limits",
                "object_limits",
                "floors",
                "warn_improvement",
                "warn_near_limit",
                "exact",
                "allow_count_change",
                "allow_symmetric_change",
                "require_significance",
                "min_detectable",
                "correction"});
  if (const auto schema = r.OptionalString(root, "", "schema")) {
    if (*schema != kConfigSchema) {
      r.Fail("schema", fmt::format("expected '{}', got '{}'", kConfigSchema, *schema));
    }
  }
  r.OptionalString(root, "", "comment");
  if (r.Has(root, "metrics")) {
    const std::vector<std::string> names = r.Strings(root, "", "metrics");
    options.metrics.clear();
    for (size_t i = 0; i < names.size(); ++i) {
      options.metrics.push_back(Metric(r, names[i], JsonFieldReader::Index("metrics", i)));
    }
    if (options.metrics.empty()) r.Fail("metrics", "expected at least one metric");
  }
  if (r.Has(root, "methods")) options.methods = r.Strings(root, "", "methods");
  if (r.Has(root, "objects")) options.objects = r.Strings(root, "", "objects");
  if (const json* v = r.Find(root, "", "max_drop"))
    options.max_drop = NonNegative(r, *v, "max_drop");
  if (const json* v = r.Find(root, "", "per_object_max_drop")) {
    options.per_object_max_drop = NonNegative(r, *v, "per_object_max_drop");
  }
  if (const json* v = r.Find(root, "", "bop_max_drop")) {
    options.bop_max_drop = NonNegative(r, *v, "bop_max_drop");
  }
  if (const json* v = r.Find(root, "", "bop_per_object_max_drop")) {
    options.bop_per_object_max_drop = NonNegative(r, *v, "bop_per_object_max_drop");
  }
  if (const json* ml = r.Find(root, "", "metric_limits")) {
    if (!ml->is_object()) r.Expected("metric_limits", "an object keyed by metric name", *ml);
    for (const auto& [name, value] : ml->items()) {
      const std::string path = "metric_limits." + name;
      const GateMetric metric = Metric(r, name, path);
      r.OnlyFields(value, path, {"max_drop", "per_object_max_drop"});
      MetricLimits& limits = options.metric_limits[metric];
      if (const json* v = r.Find(value, path, "max_drop")) {
        limits.max_drop = NonNegative(r, *v, path + ".max_drop");
      }
      if (const json* v = r.Find(value, path, "per_object_max_drop")) {
        limits.per_object_max_drop = NonNegative(r, *v, path + ".per_object_max_drop");
      }
    }
  }
  if (const json* ol = r.Find(root, "", "object_limits")) {
    if (!ol->is_object()) r.Expected("object_limits", "an object keyed by object name", *ol);
    for (const auto& [object, value] : ol->items()) {
      const std::string path = "object_limits." + object;
      r.OnlyFields(value, path, {"max_drop", "metric_max_drop"});
      ObjectLimits& limits = options.object_limits[object];
      if (const json* v = r.Find(value, path, "max_drop")) {
        limits.max_drop = NonNegative(r, *v, path + ".max_drop");
      }
      if (const json* mm = r.Find(value, path, "metric_max_drop")) {
        const std::string mpath = path + ".metric_max_drop";
        if (!mm->is_object()) r.Expected(mpath, "an object keyed by metric name", *mm);
        for (const auto& [name, limit] : mm->items()) {
          const std::string key = fmt::format("{}.{}", mpath, name);
          limits.metric_max_drop[Metric(r, name, key)] = NonNegative(r, limit, key);
        }
      }
    }
  }
  if (const json* floors = r.Find(root, "", "floors")) {
    if (!floors->is_array()) {
      r.Expected("floors", "an array of {metric, min, object, method}", *floors);
    }
    options.floors.clear();
    for (size_t i = 0; i < floors->size(); ++i) {
      const std::string path = JsonFieldReader::Index("floors", i);
      const json& f = (*floors)[i];
      r.OnlyFields(f, path, {"method", "object", "metric", "min"});
      GateFloor floor;
      floor.metric = Metric(r, r.String(f, path, "metric"), path + ".metric");
      floor.min = r.Number(f, path, "min");
      if (auto object = r.OptionalString(f, path, "object")) floor.object = *object;
      if (auto method = r.OptionalString(f, path, "method")) floor.method = *method;
      if (floor.object.empty()) r.Fail(path + ".object", "expected a non-empty object name");
      options.floors.push_back(floor);
    }
  }
  if (const json* v = r.Find(root, "", "warn_improvement")) {
    options.warn_improvement = NonNegative(r, *v, "warn_improvement");
  }
  if (const json* v = r.Find(root, "", "warn_near_limit")) {
    options.warn_near_limit = NonNegative(r, *v, "warn_near_limit");
    if (options.warn_near_limit > 1.0) r.Expected("warn_near_limit", "a number in [0, 1]", *v);
  }
  if (auto v = r.OptionalBool(root, "", "exact")) options.exact = *v;
  if (auto v = r.OptionalBool(root, "", "allow_count_change")) options.allow_count_change = *v;
  if (auto v = r.OptionalBool(root, "", "require_significance")) {
    options.require_significance = *v;
  }
  if (auto v = r.OptionalBool(root, "", "min_detectable")) options.min_detectable = *v;
  if (const auto v = r.OptionalString(root, "", "correction")) {
    const std::optional<PCorrection> c = ParsePCorrection(*v);
    if (!c) r.Fail("correction", fmt::format("expected none, bonferroni or holm, got '{}'", *v));
    options.correction = *c;
  }
  if (auto v = r.OptionalBool(root, "", "allow_symmetric_change")) {
    options.allow_symmetric_change = *v;
  }
  std::string error;
  if (!options.Check(&error)) throw InputError(source, "", error);
  return options;
}

GateOptions ReadGateConfig(const std::string& path, GateOptions options) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadGateConfig(in, path, std::move(options));
}

GateFloor ParseFloorSpec(const std::string& spec) {
  const std::string syntax = fmt::format(
      "--floor '{}': expected [METHOD/][OBJECT:]METRIC=MIN (or >=), e.g. "
      "adds_auc=85 or PoseCNN/024_bowl:add_auc=60",
      spec);
  GateFloor floor;
  std::string lhs;
  std::string rhs;
  if (const size_t ge = spec.find(">="); ge != std::string::npos) {
    lhs = spec.substr(0, ge);
    rhs = spec.substr(ge + 2);
  } else if (const size_t eq = spec.find('='); eq != std::string::npos) {
    lhs = spec.substr(0, eq);
    rhs = spec.substr(eq + 1);
  } else {
    throw UsageError(syntax);
  }
  if (const size_t slash = lhs.find('/'); slash != std::string::npos) {
    floor.method = lhs.substr(0, slash);
    lhs = lhs.substr(slash + 1);
    if (floor.method.empty()) throw UsageError(syntax);
  }
  if (const size_t colon = lhs.find(':'); colon != std::string::npos) {
    floor.object = lhs.substr(0, colon);
    lhs = lhs.substr(colon + 1);
    if (floor.object.empty()) throw UsageError(syntax);
  }
  const std::optional<GateMetric> metric = ParseGateMetric(lhs);
  if (!metric) throw UsageError(syntax + fmt::format(" (unknown metric '{}')", lhs));
  floor.metric = *metric;
  size_t used = 0;
  try {
    floor.min = std::stod(rhs, &used);
  } catch (const std::exception&) {
    throw UsageError(syntax);
  }
  if (used != rhs.size() || !std::isfinite(floor.min)) throw UsageError(syntax);
  return floor;
}

std::vector<GateMetric> ParseGateMetricList(const std::vector<std::string>& names,
                                            const std::string& what) {
  std::vector<GateMetric> out;
  for (const std::string& name : names) {
    if (name == "all" || name == "bop19") {  // the five summary metrics; the four BOP19 ARs
      if (name == "all") out.insert(out.end(), GateMetrics().begin(), GateMetrics().end());
      if (name == "bop19")
        out.insert(out.end(), AllBopArMetrics().begin(), AllBopArMetrics().end());
      continue;
    }
    const std::optional<GateMetric> m = ParseGateMetric(name);
    if (!m) {
      std::vector<std::string> choices;
      for (SummaryMetric g : GateMetrics()) choices.emplace_back(SummaryMetricName(g));
      for (BopArMetric g : AllBopArMetrics()) choices.emplace_back(BopArMetricName(g));
      choices.insert(choices.end(), {"all", "bop19"});
      throw UsageError(what + ": " + UnknownChoiceMessage("metric", name, choices) +
                       " (older spellings add, adds, ad-s work; docs/metrics.md)");
    }
    out.push_back(*m);
  }
  if (out.empty()) throw UsageError(what + ": expected at least one metric, got none");
  return out;
}

GateOptions ApplyGateOverrides(GateOptions options, const GateOverrides& o) {
  if (o.metrics) options.metrics = *o.metrics;
  if (o.methods) options.methods = *o.methods;
  if (o.objects) options.objects = *o.objects;
  if (o.max_drop) options.max_drop = *o.max_drop;
  if (o.per_object_max_drop) options.per_object_max_drop = *o.per_object_max_drop;
  if (o.bop_max_drop) options.bop_max_drop = *o.bop_max_drop;
  if (o.bop_per_object_max_drop) options.bop_per_object_max_drop = *o.bop_per_object_max_drop;
  if (o.warn_improvement) options.warn_improvement = *o.warn_improvement;
  if (o.warn_near_limit) options.warn_near_limit = *o.warn_near_limit;
  for (const std::string& spec : o.floors) options.floors.push_back(ParseFloorSpec(spec));
  if (o.exact) options.exact = true;
  if (o.allow_count_change) options.allow_count_change = true;
  if (o.allow_symmetric_change) options.allow_symmetric_change = true;
  if (o.require_significance) options.require_significance = true;
  if (o.min_detectable) options.min_detectable = true;
  if (o.correction) options.correction = *o.correction;
  return options;
}

}  // namespace posebench
