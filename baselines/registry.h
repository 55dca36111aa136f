// The predictor registry: one table line per predictor (baselines/registry.cc). `posebench
// predictors` lists it; `posebench predict --predictor NAME --set key=value ...` creates from it.
// How to add a predictor: baselines/predictor.h.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "baselines/predictor.h"

namespace posebench {

// Each predictor file defines one of these; registry.cc lists them in a table.
std::vector<PredictorInfo> DumpPredictorInfos();  // one per evaluate format (dump_predictor.cc)
PredictorInfo TemporalSmootherInfo();             // temporal_smoother.cc

// Every registered predictor, in the order of `posebench predictors`.
const std::vector<PredictorInfo>& Predictors();
// UsageError naming the predictor and listing the registered ones.
const PredictorInfo& FindPredictor(const std::string& name);

// The "key=value" strings of --set become a map with ParseSettings (core/options_schema.h).

// Checks `settings` against `info.options` (ParseOptions, core/options_schema.h): an unknown key
// or a value that is not of the declared type (or not one of the choices, or a kPredictor value
// that is not registered) is a UsageError naming `prefix + key` ("--set base.variable: ..."); a
// required option without a value too. Keys "P.KEY" where P is an option of type kPredictor are
// kept for that predictor.
PredictorOptions CheckOptions(const PredictorInfo& info,
                              const std::map<std::string, std::string>& settings,
                              const std::string& prefix = "");

// Finds, checks and creates. `prefix` names nested options in messages ("base.").
std::unique_ptr<Predictor> CreatePredictor(const std::string& name,
                                           const std::map<std::string, std::string>& settings,
                                           const Dataset& dataset, const RunSettings& run,
                                           const std::string& prefix = "");

// For wrappers: creates the predictor named by the kPredictor option `option` of `context` with
// the options given as "option.KEY=VALUE".
std::unique_ptr<Predictor> CreateWrappedPredictor(const PredictorContext& context,
                                                  const std::string& option = "base");

// A method name for result files: NAME, or NAME(k=v, ...) listing the options given (sorted).
std::string PredictorLabel(const std::string& name,
                           const std::map<std::string, std::string>& settings);

}  // namespace posebench
