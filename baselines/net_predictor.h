// The network predictors (videopose_transformer, convgru): a temporal head from nets/ run over
// the user's feature dump (docs/feature-dump.md), one file per sequence in the `features`
// folder. Windows follow the official dataloader with the run's L (--window) and step (--step)
// over the dump's frames, which hold every frame, so a window is the same whichever frames the
// runner shows. Only frames <= the shown one are read (causal).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "baselines/predictor.h"
#include "nets/temporal_head.h"

namespace posebench {

// The options both network predictors declare.
std::vector<OptionSpec> NetPredictorOptions(nets::HeadKind kind);
// Creates the predictor for `kind` from checked options.
std::unique_ptr<Predictor> CreateNetPredictor(nets::HeadKind kind, const PredictorContext& c);

}  // namespace posebench
