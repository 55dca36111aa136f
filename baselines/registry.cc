#include "baselines/registry.h"

#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "baselines/net_predictor.h"
#include "core/error.h"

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
