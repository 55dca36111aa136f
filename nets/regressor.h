// The pose regressor of VideoPose (official models/model.py `Linear`): u = ReLU(fcn1 y);
// r = fcn_r u, q_raw = [1 - ||r||, r] (w first, not normalised); (dx, dy) = fcn_xy u; z = fcn_z u.
// And the translation decoding of models/utils.py get_updated_pos (learn_refine).
#pragma once

#include <array>
#include <cstdint>

#include "nets/kernels.h"
#include "nets/safetensors.h"

namespace posebench::nets {

struct PoseOutput {
  std::array<float, 4> q_raw_wxyz{};  // [1 - ||r||, r0, r1, r2], not normalised
  std::array<float, 3> t_est{};       // (dx px, dy px, z m), or (Tx, Ty, Tz) without learn_refine
};

struct PinholeIntrinsics {
  double fx = 0, fy = 0, px = 0, py = 0;
};

class PoseRegressor {
 public:
  // Keys regressor.{fcn1, fcn_r, fcn_xy, fcn_z}.{weight, bias}; fcn1 takes `in_features` inputs.
  static PoseRegressor Load(const SafetensorsFile& file, int64_t in_features);
  int64_t in_features() const { return fcn1_.k; }
  int64_t hidden() const { return fcn1_.n; }
  // y: rows × in_features (row-major); out: rows results.
  void Run(const float* y, int64_t rows, int threads, PoseOutput* out) const;

 private:
  PackedMatrix fcn1_;
  PackedMatrix heads_;  // fcn_r | fcn_xy | fcn_z stacked: 6 outputs
};

// get_updated_pos: Tx = (cx + dx - px)/fx·z, Ty = (cy + dy - py)/fy·z, Tz = z with (cx, cy) the
// centre of the box x1, y1, x2, y2 (pixels).
std::array<double, 3> DecodeTranslation(const std::array<float, 3>& t_est,
                                        const std::array<float, 4>& box_xyxy,
                                        const PinholeIntrinsics& k);

}  // namespace posebench::nets
