#include "baselines/registry.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"

namespace posebench {
namespace {

// The table: one line per predictor (a file may contribute several, e.g. one per dump format).
std::vector<PredictorInfo> MakeTable() {
  std::vector<PredictorInfo> table = DumpPredictorInfos();
  table.push_back(TemporalSmootherInfo());
  table.push_back(VideoPoseTransformerPredictorInfo());
  table.push_back(ConvGruPredictorInfo());
  return table;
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

PredictorOptions CheckOptions(const PredictorInfo& info,
                              const std::map<std::string, std::string>& settings,
                              const std::string& prefix) {
  OptionsContext context;
  context.owner = fmt::format("predictor '{}'", info.name);
  context.prefix = prefix;
  context.check_predictor = [](const std::string& value) -> std::string {
    for (const PredictorInfo& p : Predictors()) {
      if (p.name == value) return "";
    }
    return "expected a registered predictor (see posebench predictors)";
  };
  return ParseOptions(info.options, settings, context);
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
