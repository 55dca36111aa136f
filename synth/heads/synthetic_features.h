// Feature dumps for a dataset with ground truth (the synthetic one): the demo's input and the
// end-to-end tests'. One dump per scene holding every frame 1, 2, ... the dataset has; each
// ground-truth instance becomes a slot whose box is centred on the projection of its
// translation. Content: the pose encoded as synth::EncodePoseFeature (for the pose-encoding
// weights: exact answers), or random N(0, 1) features of any shape (timing only).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "loaders/dataset/dataset.h"

namespace posebench {

struct SyntheticFeatureOptions {
  bool encode_pose = true;             // false: random features
  std::vector<int64_t> feature_shape;  // [D] or [C, S, S]; encode_pose needs [D], D >= 14
  double box_half_size_px = 30.0;
  uint64_t seed = 1;
  int max_frames_per_scene = 0;  // 0: every frame the dataset has
};

// Writes <folder>/<scene, 4 digits>.safetensors for each of `scenes`; returns the paths.
std::vector<std::string> WriteSyntheticFeatureDumps(const Dataset& dataset,
                                                    const std::vector<int>& scenes,
                                                    const std::string& folder,
                                                    const SyntheticFeatureOptions& options);

}  // namespace posebench
