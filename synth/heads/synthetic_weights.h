// Weights for benchmarks, the demo and tests, under the official checkpoint's key names:
// random ones at any size, and "pose-encoding" ones whose output is exactly the pose written
// into a feature by EncodePoseFeature (so an end-to-end run over a synthetic dataset has known
// answers).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nets/safetensors.h"

namespace posebench::synth {

struct TransformerSizes {
  int64_t d_in = 768, d_model = 768, layers = 4, heads = 4, positions = 1024,
          regressor_hidden = 512;
};
struct ConvGruSizes {
  int64_t c_in = 512, roi = 12, regressor_hidden = 512;
  std::vector<int64_t> hidden = {64, 64};
  int64_t kernel = 3;
};

// N(0, 0.02²) weights (fcn_z bias 0.8) with metadata model, n_head, ...; deterministic per seed.
nets::SafetensorsWriter RandomTransformerWeights(const TransformerSizes& sizes, uint64_t seed);
nets::SafetensorsWriter RandomConvGruWeights(const ConvGruSizes& sizes, uint64_t seed);

// The feature of an object at pose (q_wxyz, t) whose box is centred on the projection of t:
// [r (3), 0, 0, Tz, -r, 0, 0, -Tz, s, -s, 0...] of length d (>= 14), with r = xyz / (w + |xyz|)
// (w >= 0), so that normalise([1 - |r|, r]) = q, and s making the LayerNorm variance 1.
std::vector<float> EncodePoseFeature(const std::array<double, 4>& q_wxyz,
                                     const std::array<double, 3>& t_m, int64_t d);
// Transformer weights (d_in = d_model = d) that return the keyframe's encoded pose: identity
// encoder, zero positions and zero block outputs (the residual stream passes through), ln_f
// undoing its own normalisation, a regressor reading the ± pairs through its ReLU.
nets::SafetensorsWriter PoseEncodingTransformerWeights(int64_t d, int64_t layers, int64_t heads,
                                                       int64_t positions);

}  // namespace posebench::synth
