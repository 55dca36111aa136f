#include "nets/ops.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace posebench::nets {

void LayerNormRows(float* x, int64_t rows, int64_t cols, const float* gamma, const float* beta,
                   float eps) {
  for (int64_t r = 0; r < rows; ++r) {
    float* row = x + r * cols;
    double mean = 0.0;
    for (int64_t j = 0; j < cols; ++j) mean += row[j];
    mean /= static_cast<double>(cols);
    double var = 0.0;
    for (int64_t j = 0; j < cols; ++j) {
      const double d = row[j] - mean;
      var += d * d;
    }
    var /= static_cast<double>(cols);
    const double inv = 1.0 / std::sqrt(var + static_cast<double>(eps));
    for (int64_t j = 0; j < cols; ++j) {
      row[j] = static_cast<float>((row[j] - mean) * inv * gamma[j] + beta[j]);
    }
  }
}

namespace {

// exp(x) for the GELU's tanh, in plain arithmetic the compiler vectorises (std::tanh does not):
// Cody-Waite range reduction x = k ln2 + r and the Cephes expf polynomial, relative error
// about 2e-7 over the clamped range (|x| <= 80: e^80 is far beyond where tanh is 1 in float).
inline float ExpForTanh(float x) {
  x = x < -80.0f ? -80.0f : (x > 80.0f ? 80.0f : x);
  const float kf = x * 1.44269504088896341f + (x >= 0.0f ? 0.5f : -0.5f);
  const auto k = static_cast<int32_t>(kf);  // round to nearest (truncation after +-0.5)
  const float n = static_cast<float>(k);
  const float r = (x - n * 0.693359375f) + n * 2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = p * r * r + r + 1.0f;
  const auto bits = static_cast<uint32_t>(k + 127) << 23;  // 2^k, k in [-116, 116]
  float scale;
  std::memcpy(&scale, &bits, sizeof(scale));
  return p * scale;
}

}  // namespace

void GeluNewInPlace(float* x, int64_t n) {
  const float k = 0.7978845608028654f;  // sqrt(2/pi)
  for (int64_t i = 0; i < n; ++i) {
    const float v = x[i];
    const float y = k * (v + 0.044715f * v * v * v);
    // tanh(y) = 1 - 2 / (e^{2y} + 1): exact at both ends (e^{2y} -> 0 gives -1, -> inf gives 1).
    const float t = 1.0f - 2.0f / (ExpForTanh(2.0f * y) + 1.0f);
    x[i] = 0.5f * v * (1.0f + t);
  }
}

void ReluInPlace(float* x, int64_t n) {
  for (int64_t i = 0; i < n; ++i) x[i] = x[i] > 0.0f ? x[i] : 0.0f;
}

float Sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

}  // namespace posebench::nets
