// float32 kernels of the network heads: C = A·B + bias with B packed once (the weights), on the
// AVX2+FMA path (kernels_avx2.cc, compiled with -mavx2 -mfma) or the portable path (plain C++,
// the default Debian x86-64 target: SSE2). The path is chosen once at run time:
// __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"), unless the environment
// variable POSEBENCH_SIMD=sse2 forces the portable one. Both paths sum every output element in
// the same order whatever the thread count (threads split the output columns), so results do
// not depend on the number of threads; the two paths differ by float rounding only (FMA).
#pragma once

#include <cstdint>
#include <vector>

namespace posebench::nets {

enum class SimdPath { kPortable, kAvx2Fma };
const char* SimdPathName(SimdPath path);  // "sse2" / "avx2+fma"
// The path in use (chosen on first use).
SimdPath ActiveSimdPath();
// Whether this CPU can run `path`.
bool SimdPathSupported(SimdPath path);
// Switches the path (tests and benchmarks compare both); false, and no change, when the CPU
// lacks it. Not thread-safe: call it between runs, never during one.
bool SetSimdPath(SimdPath path);

// B [k, n] in column panels of kPanelWidth, each panel k rows of kPanelWidth floats (zero
// padded), plus a zero-padded bias.
struct PackedMatrix {
  static constexpr int64_t kPanelWidth = 16;
  int64_t k = 0;
  int64_t n = 0;
  std::vector<float> panels;
  std::vector<float> bias;  // n rounded up to kPanelWidth
  int64_t NumPanels() const { return (n + kPanelWidth - 1) / kPanelWidth; }
};

// Packs a row-major [k, n] matrix (Hugging Face Conv1D weights) and an optional bias [n].
PackedMatrix PackKN(const float* b, int64_t k, int64_t n, const float* bias);
// Packs the transpose of a row-major [n, k] matrix (torch nn.Linear / Conv2d weights [out, in]).
PackedMatrix PackNK(const float* w, int64_t n, int64_t k, const float* bias);

// C[m, n] = A[m, k]·B + bias; A row stride lda, C row stride ldc (row-major). `threads` > 1
// splits B's panels between OpenMP threads when the product is large enough to pay for it.
void Gemm(const float* a, int64_t m, int64_t lda, const PackedMatrix& b, float* c, int64_t ldc,
          int threads);

// Measured FMA peak of this CPU, GFLOP per CPU-second of one core (AVX2+FMA; 0 without it): 10
// independent 8-wide FMA chains for about `seconds` of thread CPU time.
double MeasureAvx2PeakGflops(double seconds);

// Reference product in double (tests): C = A·B + bias with B given row-major [k, n].
void GemmReference(const float* a, int64_t m, int64_t k, const float* b, int64_t n,
                   const float* bias, float* c);

}  // namespace posebench::nets
