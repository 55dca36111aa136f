// What `posebench predict`, `ablate` and `demo` share: the dataset, the frames and the boxes of
// a predictor run, from the same options (docs/predictors.md).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "baselines/run.h"
#include "loaders/dataset.h"

namespace posebench::cli {

struct PredictorRunArgs {
  std::string dataset;
  std::string layout = "auto";
  std::string predictor;
  std::vector<std::string> settings;  // --set key=value
  std::string boxes = "gt";
  std::string frames;  // empty or "keyframes": the dataset's default frames; "all"; a list file
  int step = 1;
  bool quiet = false;
};

// Adds --dataset, --layout, --predictor, --set, --boxes, --frames, --step, --quiet.
void AddPredictorRunOptions(CLI::App& app, PredictorRunArgs& args);

// The frames before the step: keyframes, all, or the list file (order checked by the schedule).
std::vector<FrameId> SelectPredictFrames(const Dataset& dataset, const std::string& frames);
std::string FramesLabel(const std::string& frames);

// A human-readable rate line: "N frames in S s: F frames/s, O object-windows/s".
std::string RateLine(const PredictionRun& run);

}  // namespace posebench::cli
