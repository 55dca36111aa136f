#include "baselines/registry.h"

#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "baselines/net_predictor.h"
#include "core/error.h"
#include "core/text.h"

namespace posebench {
namespace {

// The network heads run natively over dumped backbone features or an ONNX backbone
// (baselines/net_predictor.h, nets/, docs/feature-dump.md): one predictor per head kind.
PredictorInfo NetPredictorInfo(std::string name, std::string help, nets::HeadKind kind) {
  return {std::move(name), std::move(help), NetPredictorOptions(kind),
          [kind](const PredictorContext& c) { return CreateNetPredictor(kind, c); }};
}

// The table: one line per predictor (a file may contribute several, e.g. one per dump format).
std::vector<PredictorInfo> MakeTable() {
  std::vector<PredictorInfo> table = DumpPredictorInfos();
  table.push_back(TemporalSmootherInfo());
  // The VideoPose temporal transformer head and pose regressor (nets/videopose_transformer.h).
  table.push_back(NetPredictorInfo(
      "videopose_transformer",
      "VideoPose GPT-2 temporal head + pose regressor over a feature dump or an ONNX backbone "
      "(--set weights= and features= or backbone=)",
      nets::HeadKind::kTransformer));
  // The paper's ConvGRU video baseline: stacked ConvGRU cells + the pose regressor over ROI
  // feature maps (nets/convgru.h).
  table.push_back(NetPredictorInfo(
      "convgru",
      "ConvGRU video baseline + pose regressor over a feature dump of ROI maps or an ONNX "
      "backbone (--set weights= and features= or backbone=)",
      nets::HeadKind::kConvGru));
  return table;
}

std::string CheckValue(const OptionSpec& spec, const std::string& value) {
  switch (spec.type) {
    case OptionType::kString:
    case OptionType::kPath:
      return "";
    case OptionType::kInt: {
      const std::optional<long long> v = ParseInt(value);
      if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()) {
        return "expected an integer";
      }
      return "";
    }
    case OptionType::kDouble: {
      const std::optional<double> v = ParseDouble(value);
      if (!v || !std::isfinite(*v)) return "expected a finite number";
      return "";
    }
    case OptionType::kBool:
      return value == "true" || value == "false" ? "" : "expected true or false";
    case OptionType::kChoice:
      for (const std::string& c : spec.choices) {
        if (c == value) return "";
      }
      return fmt::format("expected one of {}", fmt::join(spec.choices, ", "));
    case OptionType::kPredictor:
      for (const PredictorInfo& p : Predictors()) {
        if (p.name == value) return "";
      }
      return "expected a registered predictor (see posebench predictors)";
  }
  return "unknown type";
}

}  // namespace

const std::vector<PredictorInfo>& Predictors() {
  static const std::vector<PredictorInfo> table = MakeTable();
  return table;
}

const PredictorInfo& FindPredictor(const std::string& name) {
  std::vector<std::string> names;
  for (const PredictorInfo& p : Predictors()) {
    if (p.name == name) return p;
    names.push_back(p.name);
  }
  throw UsageError(fmt::format("--predictor: unknown predictor '{}' (registered: {})", name,
                               fmt::join(names, ", ")));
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
      throw UsageError(fmt::format("--set {}: given twice", key));
    }
  }
  return out;
}

PredictorOptions CheckOptions(const PredictorInfo& info,
                              const std::map<std::string, std::string>& settings,
                              const std::string& prefix) {
  std::map<std::string, std::string> values;
  std::map<std::string, std::string> nested;
  for (const auto& [key, value] : settings) {
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& o : info.options) {
      if (o.name == key) spec = &o;
    }
    if (spec == nullptr) {
      const size_t dot = key.find('.');
      bool nests = false;
      if (dot != std::string::npos) {
        for (const OptionSpec& o : info.options) {
          nests = nests || (o.type == OptionType::kPredictor && o.name == key.substr(0, dot));
        }
      }
      if (!nests) {
        std::vector<std::string> names;
        for (const OptionSpec& o : info.options) names.push_back(o.name);
        throw UsageError(fmt::format(
            "--set {}{}: predictor '{}' has no option '{}' (options: {})", prefix, key, info.name,
            key, names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
      }
      nested[key] = value;
      continue;
    }
    const std::string problem = CheckValue(*spec, value);
    if (!problem.empty()) {
      throw UsageError(fmt::format("--set {}{}={}: {} ({} option of predictor '{}')", prefix, key,
                                   value, problem, OptionTypeName(spec->type), info.name));
    }
    if (spec->required && value.empty()) {
      throw UsageError(fmt::format("--set {}{}: expected a value", prefix, key));
    }
    values[key] = value;
  }
  for (const OptionSpec& o : info.options) {
    if (values.count(o.name)) continue;
    if (o.required) {
      throw UsageError(fmt::format("predictor '{}' needs --set {}{}=... ({})", info.name, prefix,
                                   o.name, o.meaning));
    }
    values[o.name] = o.default_value;
  }
  return PredictorOptions(std::move(values), std::move(nested));
}

std::unique_ptr<Predictor> CreatePredictor(const std::string& name,
                                           const std::map<std::string, std::string>& settings,
                                           const Dataset& dataset, const RunSettings& run,
                                           const std::string& prefix) {
  const PredictorInfo& info = FindPredictor(name);
  std::string error;
  if (!run.Check(&error)) throw UsageError(error);
  PredictorContext context{dataset, run, CheckOptions(info, settings, prefix)};
  return info.create(context);
}

std::unique_ptr<Predictor> CreateWrappedPredictor(const PredictorContext& context,
                                                  const std::string& option) {
  return CreatePredictor(context.options.GetString(option), context.options.Sub(option),
                         context.dataset, context.run, option + ".");
}

std::string PredictorLabel(const std::string& name,
                           const std::map<std::string, std::string>& settings) {
  if (settings.empty()) return name;
  std::vector<std::string> parts;
  for (const auto& [key, value] : settings) parts.push_back(key + "=" + value);
  return fmt::format("{}({})", name, fmt::join(parts, ", "));
}

}  // namespace posebench
