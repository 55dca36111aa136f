// Test helpers of baselines/: a small synthetic dataset (posebench synth) and predictor settings
// that replay its simulated methods.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "baselines/run.h"
#include "loaders/dataset/dataset.h"

namespace posebench::testing_support {

// Writes a synthetic dataset (every frame a keyframe, so every dump has every frame) into a fresh
// folder, plus PoseRBPF outputs of it in both forms, and returns its root.
std::string WriteTestDataset(const std::string& name, int num_scenes, int frames_per_scene);

// `--set` settings replaying the simulated method of `format` (posecnn, densefusion, bop,
// videopose, poserbpf, poserbpf-log) of the dataset at `root`; empty when it has none.
std::map<std::string, std::string> DumpSettings(const std::string& format, const std::string& root);

// Creates the predictor and runs it over `frames` (gt boxes) with window L.
PredictionRun RunOn(const Dataset& dataset, const std::string& predictor,
                    const std::map<std::string, std::string>& settings,
                    const std::vector<FrameId>& frames, int window);

// `--set` settings running `predictor` (videopose_transformer or convgru) on the dataset at
// `root` (tests): writes ROOT/net_predictors/ once — pose-encoding transformer weights and pose
// features (exact answers), random ConvGRU weights and random ROI maps — for every scene of the
// dataset's default frames. Empty for any other predictor.
std::map<std::string, std::string> NetPredictorTestSettings(const std::string& predictor,
                                                            const std::string& root);

}  // namespace posebench::testing_support
