#include "gate/gate_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_input.h"
#include "core/text.h"

namespace posebench {
namespace {

using nlohmann::json;

constexpr const char* kConfigSchema = "posebench.gate-config/1";

bool IsNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

// Reads config fields with errors that name the source and the key path.
class ConfigReader {
 public:
  explicit ConfigReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& expected) const {
    throw InputError(source_, fmt::format("key '{}'", path), expected);
  }
  void OnlyKeys(const json& object, const std::string& path,
                const std::set<std::string>& allowed) const {
    if (!object.is_object())
      Fail(path, fmt::format("expected an object, got {}", object.type_name()));
    for (const auto& [key, value] : object.items()) {
      if (allowed.count(key) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(
            Join(path, key),
            fmt::format("unknown key (expected one of: {}{})", list,
                        DidYouMean(key, std::vector<std::string>(allowed.begin(), allowed.end()))));
      }
    }
  }
  double NonNegative(const json& v, const std::string& path) const {
    if (!v.is_number() || !IsNonNegative(v.get<double>())) {
      Fail(path, fmt::format("expected a number >= 0, got {}", v.dump()));
    }
    return v.get<double>();
  }
  double Number(const json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, fmt::format("expected a number, got {}", v.dump()));
    return v.get<double>();
  }
  bool Bool(const json& v, const std::string& path) const {
    if (!v.is_boolean()) Fail(path, fmt::format("expected true or false, got {}", v.dump()));
    return v.get<bool>();
  }
  std::string String(const json& v, const std::string& path) const {
    if (!v.is_string()) Fail(path, fmt::format("expected a string, got {}", v.dump()));
    return v.get<std::string>();
  }
  std::vector<std::string> Strings(const json& v, const std::string& path) const {
    if (!v.is_array()) Fail(path, fmt::format("expected an array of strings, got {}", v.dump()));
    std::vector<std::string> out;
    for (size_t i = 0; i < v.size(); ++i)
      out.push_back(String(v[i], fmt::format("{}[{}]", path, i)));
    return out;
  }
  GateMetric Metric(const std::string& name, const std::string& path) const {
    const std::optional<GateMetric> m = ParseGateMetric(name);
    if (!m) {
      Fail(path, fmt::format("unknown metric '{}' (expected add_auc, adds_auc, add_or_adds_auc, "
                             "add_lt_2cm or adds_lt_2cm)",
                             name));
    }
    return *m;
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

std::string FormatLimit(const char* field, double v) {
  return fmt::format("{} = {}: must be a finite number >= 0", field, v);
}

}  // namespace

const std::vector<GateMetric>& AllGateMetrics() {
  static const std::vector<GateMetric> all = {GateMetric::kAddAuc, GateMetric::kAddsAuc,
                                              GateMetric::kAddOrAddsAuc, GateMetric::kAddLt2cm,
                                              GateMetric::kAddsLt2cm};
  return all;
}

const char* GateMetricName(GateMetric metric) {
  switch (metric) {
    case GateMetric::kAddAuc:
      return "add_auc";
    case GateMetric::kAddsAuc:
      return "adds_auc";
    case GateMetric::kAddOrAddsAuc:
      return "add_or_adds_auc";
    case GateMetric::kAddLt2cm:
      return "add_lt_2cm";
    case GateMetric::kAddsLt2cm:
      return "adds_lt_2cm";
  }
  return "?";
}

std::optional<GateMetric> ParseGateMetric(const std::string& name) {
  // The one parser of metric names on every command (eval/summary.h: canonical names and the
  // older spellings add, adds, ad-s, ...).
  const std::optional<SummaryMetric> metric = ParseSummaryMetric(name);
  if (!metric) return std::nullopt;
  for (GateMetric m : AllGateMetrics()) {
    if (std::string_view(SummaryMetricName(*metric)) == GateMetricName(m)) return m;
  }
  return std::nullopt;
}

double StoredMetricValue(const SummaryRow& row, GateMetric metric) {
  switch (metric) {
    case GateMetric::kAddAuc:
      return row.add_auc;
    case GateMetric::kAddsAuc:
      return row.adds_auc;
    case GateMetric::kAddOrAddsAuc:
      return row.add_or_adds_auc;
    case GateMetric::kAddLt2cm:
      return row.add_lt_2cm;
    case GateMetric::kAddsLt2cm:
      return row.adds_lt_2cm;
  }
  return 0.0;
}

bool DependsOnSymmetricSet(GateMetric metric) { return metric == GateMetric::kAddOrAddsAuc; }

double GateUnitsScale(GateMetric metric) {
  return metric == GateMetric::kAddLt2cm || metric == GateMetric::kAddsLt2cm ? 100.0 : 1.0;
}

bool GateOptions::Check(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!exact && metrics.empty()) return fail("metrics is empty: name at least one metric");
  if (exact && Paired()) {
    return fail(fmt::format("{} = true: not with exact (zero tolerance has no noise to test)",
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
      return fail(fmt::format("floors[{}].min = {}: must be a finite number", i, floors[i].min));
    }
    if (floors[i].object.empty()) return fail(fmt::format("floors[{}].object is empty", i));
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
          "allow_symmetric_change: only for gates on ADD and ADD-S, but ADD(-S) "
          "(add_or_adds_auc, which depends on the symmetric set) is gated: gate e.g. the metrics "
          "add_auc,adds_auc, without exact mode or add_or_adds_auc floors");
    }
  }
  if (!(warn_near_limit >= 0.0 && warn_near_limit <= 1.0)) {
    return fail(fmt::format("warn_near_limit = {}: must be in [0, 1]", warn_near_limit));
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
  return all ? max_drop : per_object_max_drop;
}

GateOptions ReadGateConfig(std::istream& in, const std::string& source, GateOptions options) {
  const json root = ReadJsonStrict(in, source);
  const ConfigReader r(source);
  if (!root.is_object()) throw InputError(source, "", "expected a JSON object at the top level");
  r.OnlyKeys(
      root, "",
      {"schema", "comment", "metrics", "methods", "objects", "max_drop", "per_object_max_drop",
       "metric_limits", "object_limits", "floors", "warn_improvement", "warn_near_limit", "exact",
       "allow_count_change", "allow_symmetric_change", "require_significance", "min_detectable"});
  if (root.contains("schema")) {
    const std::string schema = r.String(root["schema"], "schema");
    if (schema != kConfigSchema) {
      r.Fail("schema", fmt::format("expected '{}', got '{}'", kConfigSchema, schema));
    }
  }
  if (root.contains("comment")) r.String(root["comment"], "comment");
  if (root.contains("metrics")) {
    const std::vector<std::string> names = r.Strings(root["metrics"], "metrics");
    options.metrics.clear();
    for (size_t i = 0; i < names.size(); ++i) {
      options.metrics.push_back(r.Metric(names[i], fmt::format("metrics[{}]", i)));
    }
    if (options.metrics.empty()) r.Fail("metrics", "expected at least one metric");
  }
  if (root.contains("methods")) options.methods = r.Strings(root["methods"], "methods");
  if (root.contains("objects")) options.objects = r.Strings(root["objects"], "objects");
  if (root.contains("max_drop")) options.max_drop = r.NonNegative(root["max_drop"], "max_drop");
  if (root.contains("per_object_max_drop")) {
    options.per_object_max_drop = r.NonNegative(root["per_object_max_drop"], "per_object_max_drop");
  }
  if (root.contains("metric_limits")) {
    const json& ml = root["metric_limits"];
    if (!ml.is_object()) r.Fail("metric_limits", "expected an object keyed by metric name");
    for (const auto& [name, value] : ml.items()) {
      const std::string path = "metric_limits." + name;
      const GateMetric metric = r.Metric(name, path);
      r.OnlyKeys(value, path, {"max_drop", "per_object_max_drop"});
      MetricLimits& limits = options.metric_limits[metric];
      if (value.contains("max_drop")) {
        limits.max_drop = r.NonNegative(value["max_drop"], path + ".max_drop");
      }
      if (value.contains("per_object_max_drop")) {
        limits.per_object_max_drop =
            r.NonNegative(value["per_object_max_drop"], path + ".per_object_max_drop");
      }
    }
  }
  if (root.contains("object_limits")) {
    const json& ol = root["object_limits"];
    if (!ol.is_object()) r.Fail("object_limits", "expected an object keyed by object name");
    for (const auto& [object, value] : ol.items()) {
      const std::string path = "object_limits." + object;
      r.OnlyKeys(value, path, {"max_drop", "metric_max_drop"});
      ObjectLimits& limits = options.object_limits[object];
      if (value.contains("max_drop")) {
        limits.max_drop = r.NonNegative(value["max_drop"], path + ".max_drop");
      }
      if (value.contains("metric_max_drop")) {
        const json& mm = value["metric_max_drop"];
        const std::string mpath = path + ".metric_max_drop";
        if (!mm.is_object()) r.Fail(mpath, "expected an object keyed by metric name");
        for (const auto& [name, limit] : mm.items()) {
          const std::string key = fmt::format("{}.{}", mpath, name);
          limits.metric_max_drop[r.Metric(name, key)] = r.NonNegative(limit, key);
        }
      }
    }
  }
  if (root.contains("floors")) {
    const json& floors = root["floors"];
    if (!floors.is_array()) r.Fail("floors", "expected an array of {metric, min, object, method}");
    options.floors.clear();
    for (size_t i = 0; i < floors.size(); ++i) {
      const std::string path = fmt::format("floors[{}]", i);
      const json& f = floors[i];
      r.OnlyKeys(f, path, {"method", "object", "metric", "min"});
      if (!f.contains("metric")) r.Fail(path + ".metric", "missing");
      if (!f.contains("min")) r.Fail(path + ".min", "missing");
      GateFloor floor;
      floor.metric = r.Metric(r.String(f["metric"], path + ".metric"), path + ".metric");
      floor.min = r.Number(f["min"], path + ".min");
      if (f.contains("object")) floor.object = r.String(f["object"], path + ".object");
      if (f.contains("method")) floor.method = r.String(f["method"], path + ".method");
      if (floor.object.empty()) r.Fail(path + ".object", "expected a non-empty object name");
      options.floors.push_back(floor);
    }
  }
  if (root.contains("warn_improvement")) {
    options.warn_improvement = r.NonNegative(root["warn_improvement"], "warn_improvement");
  }
  if (root.contains("warn_near_limit")) {
    options.warn_near_limit = r.NonNegative(root["warn_near_limit"], "warn_near_limit");
    if (options.warn_near_limit > 1.0) r.Fail("warn_near_limit", "expected a number in [0, 1]");
  }
  if (root.contains("exact")) options.exact = r.Bool(root["exact"], "exact");
  if (root.contains("allow_count_change")) {
    options.allow_count_change = r.Bool(root["allow_count_change"], "allow_count_change");
  }
  if (root.contains("require_significance")) {
    options.require_significance = r.Bool(root["require_significance"], "require_significance");
  }
  if (root.contains("min_detectable")) {
    options.min_detectable = r.Bool(root["min_detectable"], "min_detectable");
  }
  if (root.contains("allow_symmetric_change")) {
    options.allow_symmetric_change =
        r.Bool(root["allow_symmetric_change"], "allow_symmetric_change");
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
    if (name == "all") {
      out.insert(out.end(), AllGateMetrics().begin(), AllGateMetrics().end());
      continue;
    }
    const std::optional<GateMetric> m = ParseGateMetric(name);
    if (!m) {
      std::vector<std::string> choices;
      for (GateMetric g : AllGateMetrics()) choices.emplace_back(GateMetricName(g));
      choices.emplace_back("all");
      throw UsageError(what + ": " + UnknownChoiceMessage("metric", name, choices) +
                       " (older spellings add, adds, ad-s work; docs/metrics.md)");
    }
    out.push_back(*m);
  }
  if (out.empty()) throw UsageError(what + ": name at least one metric");
  return out;
}

GateOptions ApplyGateOverrides(GateOptions options, const GateOverrides& o) {
  if (o.metrics) options.metrics = *o.metrics;
  if (o.methods) options.methods = *o.methods;
  if (o.objects) options.objects = *o.objects;
  if (o.max_drop) options.max_drop = *o.max_drop;
  if (o.per_object_max_drop) options.per_object_max_drop = *o.per_object_max_drop;
  if (o.warn_improvement) options.warn_improvement = *o.warn_improvement;
  if (o.warn_near_limit) options.warn_near_limit = *o.warn_near_limit;
  for (const std::string& spec : o.floors) options.floors.push_back(ParseFloorSpec(spec));
  if (o.exact) options.exact = true;
  if (o.allow_count_change) options.allow_count_change = true;
  if (o.allow_symmetric_change) options.allow_symmetric_change = true;
  if (o.require_significance) options.require_significance = true;
  if (o.min_detectable) options.min_detectable = true;
  return options;
}

}  // namespace posebench
