// Row-wise operations of the heads (float32 storage, double accumulation where a sum is long).
#pragma once

#include <cstdint>
#include <vector>

namespace posebench::nets {

// y = (x - mean) / sqrt(var + eps) * gamma + beta per row of `cols` (biased variance, as
// torch.nn.LayerNorm); in place.
void LayerNormRows(float* x, int64_t rows, int64_t cols, const float* gamma, const float* beta,
                   float eps);
// Hugging Face gelu_new (the tanh form): 0.5 x (1 + tanh(sqrt(2/pi) (x + 0.044715 x^3))).
void GeluNewInPlace(float* x, int64_t n);
void ReluInPlace(float* x, int64_t n);
float Sigmoid(float x);

}  // namespace posebench::nets
