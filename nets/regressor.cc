#include "nets/regressor.h"

#include <cmath>
#include <vector>

#include "nets/ops.h"

namespace posebench::nets {

PoseRegressor PoseRegressor::Load(const SafetensorsFile& file, int64_t in_features) {
  PoseRegressor reg;
  const Tensor w1 = file.Float32(ResolveKey(file, "regressor.fcn1.weight"), {-1, in_features});
  const int64_t hidden = w1.shape[0];
  const Tensor b1 = file.Float32(ResolveKey(file, "regressor.fcn1.bias"), {hidden});
  reg.fcn1_ = PackNK(w1.data.data(), hidden, in_features, b1.data.data());
  std::vector<float> w(static_cast<size_t>(6 * hidden));
  std::vector<float> b(6);
  int64_t row = 0;
  for (const auto& [name, outputs] :
       {std::pair<const char*, int64_t>{"fcn_r", 3}, {"fcn_xy", 2}, {"fcn_z", 1}}) {
    const std::string prefix = std::string("regressor.") + name;
    const Tensor wi = file.Float32(ResolveKey(file, prefix + ".weight"), {outputs, hidden});
    const Tensor bi = file.Float32(ResolveKey(file, prefix + ".bias"), {outputs});
    std::copy(wi.data.begin(), wi.data.end(), w.begin() + row * hidden);
    std::copy(bi.data.begin(), bi.data.end(), b.begin() + row);
    row += outputs;
  }
  reg.heads_ = PackNK(w.data(), 6, hidden, b.data());
  return reg;
}

void PoseRegressor::Run(const float* y, int64_t rows, int threads, PoseOutput* out) const {
  std::vector<float> u(static_cast<size_t>(rows * fcn1_.n));
  Gemm(y, rows, fcn1_.k, fcn1_, u.data(), fcn1_.n, threads);
  ReluInPlace(u.data(), static_cast<int64_t>(u.size()));
  std::vector<float> o(static_cast<size_t>(rows * 6));
  Gemm(u.data(), rows, fcn1_.n, heads_, o.data(), 6, threads);
  for (int64_t i = 0; i < rows; ++i) {
    const float* v = o.data() + i * 6;
    const double norm =
        std::sqrt(static_cast<double>(v[0]) * v[0] + static_cast<double>(v[1]) * v[1] +
                  static_cast<double>(v[2]) * v[2]);
    out[i].q_raw_wxyz = {static_cast<float>(1.0 - norm), v[0], v[1], v[2]};
    out[i].t_est = {v[3], v[4], v[5]};
  }
}

std::array<double, 3> DecodeTranslation(const std::array<float, 3>& t_est,
                                        const std::array<float, 4>& box_xyxy,
                                        const PinholeIntrinsics& k) {
  const double cx = (static_cast<double>(box_xyxy[0]) + box_xyxy[2]) / 2.0;
  const double cy = (static_cast<double>(box_xyxy[1]) + box_xyxy[3]) / 2.0;
  const double z = t_est[2];
  return {(cx + t_est[0] - k.px) / k.fx * z, (cy + t_est[1] - k.py) / k.fy * z, z};
}

}  // namespace posebench::nets
