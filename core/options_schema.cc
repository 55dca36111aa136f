#include "core/options_schema.h"

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

bool InRange(const OptionSpec& spec, double v) {
  if (spec.min && (spec.min_exclusive ? !(v > *spec.min) : !(v >= *spec.min))) return false;
  return !(spec.max && !(v <= *spec.max));
}

}  // namespace

OptionSpec Ranged(OptionSpec spec, std::optional<double> min, std::optional<double> max,
                  bool min_exclusive) {
  POSEBENCH_CHECK(spec.type == OptionType::kInt || spec.type == OptionType::kDouble);
  spec.min = min;
  spec.max = max;
  spec.min_exclusive = min_exclusive;
  return spec;
}

std::string OptionRangeText(const OptionSpec& spec) {
  if (!spec.min && !spec.max) return "";
  return fmt::format("{}{}, {}{}", spec.min_exclusive || !spec.min ? "(" : "[",
                     spec.min ? fmt::format("{:g}", *spec.min) : "-inf",
                     spec.max ? fmt::format("{:g}", *spec.max) : "inf", spec.max ? "]" : ")");
}

std::string CheckOptionRange(const std::vector<OptionSpec>& schema, const std::string& name,
                             double value) {
  for (const OptionSpec& spec : schema) {
    if (spec.name != name) continue;
    POSEBENCH_CHECK(spec.min || spec.max);
    if (InRange(spec, value)) return "";
    return fmt::format("{}={:g}: expected a number in {}", name, value, OptionRangeText(spec));
  }
  POSEBENCH_CHECK(false && "no such option in the schema");
  return "";
}

const char* OptionTypeName(OptionType type) {
  switch (type) {
    case OptionType::kString:
      return "string";
    case OptionType::kPath:
      return "path";
    case OptionType::kInt:
      return "int";
    case OptionType::kDouble:
      return "double";
    case OptionType::kBool:
      return "bool";
    case OptionType::kChoice:
      return "choice";
    case OptionType::kPredictor:
      return "predictor";
  }
  return "?";
}

OptionValues::OptionValues(std::map<std::string, std::string> values,
                           std::map<std::string, std::string> nested)
    : values_(std::move(values)), nested_(std::move(nested)) {}

bool OptionValues::Has(const std::string& name) const {
  const auto it = values_.find(name);
  return it != values_.end() && !it->second.empty();
}

const std::string& OptionValues::GetString(const std::string& name) const {
  const auto it = values_.find(name);
  POSEBENCH_CHECK_MSG(it != values_.end(), "option '" + name + "' is not declared");
  return it->second;
}

int OptionValues::GetInt(const std::string& name) const {
  const std::optional<long long> v = ParseInt(GetString(name));
  POSEBENCH_CHECK_MSG(v.has_value(), "option '" + name + "' is not an int");
  return static_cast<int>(*v);
}

double OptionValues::GetDouble(const std::string& name) const {
  const std::optional<double> v = ParseDouble(GetString(name));
  POSEBENCH_CHECK_MSG(v.has_value(), "option '" + name + "' is not a number");
  return *v;
}

bool OptionValues::GetBool(const std::string& name) const {
  const std::string& v = GetString(name);
  POSEBENCH_CHECK_MSG(v == "true" || v == "false", "option '" + name + "' is not a bool");
  return v == "true";
}

std::map<std::string, std::string> OptionValues::Sub(const std::string& prefix) const {
  std::map<std::string, std::string> out;
  const std::string p = prefix + ".";
  for (const auto& [key, value] : nested_) {
    if (key.rfind(p, 0) == 0) out[key.substr(p.size())] = value;
  }
  return out;
}

std::map<std::string, std::string> ParseSettings(const std::vector<std::string>& settings) {
  std::map<std::string, std::string> out;
  for (const std::string& s : settings) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(fmt::format("--set '{}': expected KEY=VALUE", s));
    }
    const std::string key = s.substr(0, eq);
    if (!out.emplace(key, s.substr(eq + 1)).second) {
      throw UsageError(fmt::format("--set {}: expected once, given twice", key));
    }
  }
  return out;
}

std::string CheckOptionValue(const OptionSpec& spec, const std::string& value) {
  switch (spec.type) {
    case OptionType::kString:
    case OptionType::kPath:
    case OptionType::kPredictor:
      return "";
    case OptionType::kInt: {
      const std::optional<long long> v = ParseInt(value);
      if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()) {
        return "expected an integer";
      }
      return InRange(spec, static_cast<double>(*v))
                 ? ""
                 : "expected an integer in " + OptionRangeText(spec);
    }
    case OptionType::kDouble: {
      const std::optional<double> v = ParseDouble(value);
      if (!v || !std::isfinite(*v)) return "expected a finite number";
      return InRange(spec, *v) ? "" : "expected a number in " + OptionRangeText(spec);
    }
    case OptionType::kBool:
      return value == "true" || value == "false" ? "" : "expected true or false";
    case OptionType::kChoice:
      for (const std::string& c : spec.choices) {
        if (c == value) return "";
      }
      return fmt::format("expected one of {}{}", JoinNames(spec.choices),
                         DidYouMean(value, spec.choices));
  }
  return "unknown type";
}

OptionValues ParseOptions(const std::vector<OptionSpec>& schema,
                          const std::map<std::string, std::string>& settings,
                          const OptionsContext& context) {
  const std::string& prefix = context.prefix;
  std::map<std::string, std::string> values;
  std::map<std::string, std::string> nested;
  for (const auto& [key, value] : settings) {
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& o : schema) {
      if (o.name == key) spec = &o;
    }
    if (spec == nullptr) {
      const size_t dot = key.find('.');
      bool nests = false;
      if (dot != std::string::npos) {
        for (const OptionSpec& o : schema) {
          nests = nests || (o.type == OptionType::kPredictor && o.name == key.substr(0, dot));
        }
      }
      if (!nests) {
        std::vector<std::string> names;
        for (const OptionSpec& o : schema) names.push_back(o.name);
        throw UsageError(fmt::format(
            "--set {}{}: unknown option, {} has no option '{}' (options: {}{})", prefix, key,
            context.owner, key, names.empty() ? "none" : JoinNames(names), DidYouMean(key, names)));
      }
      nested[key] = value;
      continue;
    }
    std::string problem = CheckOptionValue(*spec, value);
    if (problem.empty() && spec->type == OptionType::kPredictor) {
      POSEBENCH_CHECK_MSG(context.check_predictor != nullptr,
                          "option '" + key + "' names a predictor: no check_predictor given");
      problem = context.check_predictor(value);
    }
    if (!problem.empty()) {
      throw UsageError(fmt::format("--set {}{}={}: {} ({} option of {})", prefix, key, value,
                                   problem, OptionTypeName(spec->type), context.owner));
    }
    if (spec->required && value.empty()) {
      throw UsageError(fmt::format("--set {}{}: expected a value", prefix, key));
    }
    values[key] = value;
  }
  for (const OptionSpec& o : schema) {
    if (values.count(o.name)) continue;
    if (o.required) {
      throw UsageError(
          fmt::format("{}: missing --set {}{}=... ({})", context.owner, prefix, o.name, o.meaning));
    }
    values[o.name] = o.default_value;
  }
  return OptionValues(std::move(values), std::move(nested));
}

}  // namespace posebench
