// The AVX2+FMA GEMM kernel. Compiled with -mavx2 -mfma (nets/CMakeLists.txt), so it contains
// only intrinsics and plain C++ with internal linkage: no standard-library or Eigen template is
// instantiated here (the linker would keep one copy of such an inline function and the other
// translation units could end up calling AVX2 code on a CPU without it).
#include <immintrin.h>

#include "nets/kernels_internal.h"

namespace posebench::nets::internal {
namespace {

constexpr int64_t kNr = 16;   // panel width: two ymm registers
constexpr int64_t kMr = 6;    // rows per micro-tile: 12 accumulators + 2 B + 1 A = 15 ymm
constexpr int64_t kKc = 256;  // depth block: one 16-wide panel block is 16 KB (L1)

inline int64_t Min(int64_t a, int64_t b) { return a < b ? a : b; }

// acc[r] (+)= sum_k a[r, k]·b[k, 0:16] for r < MR; c is the tile (ncols valid columns, the
// others masked). The row loops are unrolled so the accumulators stay in registers.
template <int MR>
void MicroTile(const float* a, int64_t lda, const float* b, int64_t kc, const float* bias,
               bool first, float* c, int64_t ldc, int64_t ncols) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i mask0 = _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(ncols)), lane);
  const __m256i mask1 = _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(ncols) - 8), lane);
  __m256 acc0[MR];
  __m256 acc1[MR];
  if (first) {
    const __m256 b0 = _mm256_loadu_ps(bias);
    const __m256 b1 = _mm256_loadu_ps(bias + 8);
#pragma GCC unroll 6
    for (int r = 0; r < MR; ++r) {
      acc0[r] = b0;
      acc1[r] = b1;
    }
  } else {
#pragma GCC unroll 6
    for (int r = 0; r < MR; ++r) {
      acc0[r] = _mm256_maskload_ps(c + r * ldc, mask0);
      acc1[r] = _mm256_maskload_ps(c + r * ldc + 8, mask1);
    }
  }
  for (int64_t p = 0; p < kc; ++p) {
    const __m256 b0 = _mm256_loadu_ps(b + p * kNr);
    const __m256 b1 = _mm256_loadu_ps(b + p * kNr + 8);
#pragma GCC unroll 6
    for (int r = 0; r < MR; ++r) {
      const __m256 av = _mm256_broadcast_ss(a + r * lda + p);
      acc0[r] = _mm256_fmadd_ps(av, b0, acc0[r]);
      acc1[r] = _mm256_fmadd_ps(av, b1, acc1[r]);
    }
  }
#pragma GCC unroll 6
  for (int r = 0; r < MR; ++r) {
    _mm256_maskstore_ps(c + r * ldc, mask0, acc0[r]);
    _mm256_maskstore_ps(c + r * ldc + 8, mask1, acc1[r]);
  }
}

void Tile(int64_t rows, const float* a, int64_t lda, const float* b, int64_t kc, const float* bias,
          bool first, float* c, int64_t ldc, int64_t ncols) {
  switch (rows) {
    case 6:
      MicroTile<6>(a, lda, b, kc, bias, first, c, ldc, ncols);
      break;
    case 5:
      MicroTile<5>(a, lda, b, kc, bias, first, c, ldc, ncols);
      break;
    case 4:
      MicroTile<4>(a, lda, b, kc, bias, first, c, ldc, ncols);
      break;
    case 3:
      MicroTile<3>(a, lda, b, kc, bias, first, c, ldc, ncols);
      break;
    case 2:
      MicroTile<2>(a, lda, b, kc, bias, first, c, ldc, ncols);
      break;
    default:
      MicroTile<1>(a, lda, b, kc, bias, first, c, ldc, ncols);
      break;
  }
}

}  // namespace

void GemmPanelsAvx2Fma(const float* a, int64_t m, int64_t lda, const float* packed,
                       const float* bias, int64_t k, int64_t n, int64_t panel_begin,
                       int64_t panel_end, float* c, int64_t ldc) {
  // k == 0: C = bias (one pass with an empty depth block).
  for (int64_t k0 = 0; k0 < k || (k0 == 0 && k == 0); k0 += kKc) {
    const int64_t kc = Min(kKc, k - k0);
    for (int64_t p = panel_begin; p < panel_end; ++p) {
      const float* b = packed + p * k * kNr + k0 * kNr;
      const int64_t col = p * kNr;
      const int64_t ncols = Min(kNr, n - col);
      for (int64_t i = 0; i < m; i += kMr) {
        Tile(Min(kMr, m - i), a + i * lda + k0, lda, b, kc, bias != nullptr ? bias + col : nullptr,
             k0 == 0, c + i * ldc + col, ldc, ncols);
      }
    }
    if (k == 0) break;
  }
}

float Avx2FmaPeakLoop(int64_t iterations) {
  __m256 acc[10];
  for (int i = 0; i < 10; ++i) acc[i] = _mm256_set1_ps(static_cast<float>(i) * 1e-3f);
  const __m256 a = _mm256_set1_ps(0.999999f);
  const __m256 b = _mm256_set1_ps(1e-7f);
  for (int64_t it = 0; it < iterations; ++it) {
    for (int i = 0; i < 10; ++i) acc[i] = _mm256_fmadd_ps(acc[i], a, b);
  }
  __m256 sum = acc[0];
  for (int i = 1; i < 10; ++i) sum = _mm256_add_ps(sum, acc[i]);
  alignas(32) float out[8];
  _mm256_store_ps(out, sum);
  return out[0] + out[7];
}

}  // namespace posebench::nets::internal
