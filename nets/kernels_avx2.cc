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

// acc[r] (+)= sum_k a[r, k]·b[k, 0:16] for r < MR; c is the tile (ncols valid columns).
template <int MR>
void MicroTile(const float* a, int64_t lda, const float* b, int64_t kc, const float* bias,
               bool first, float* c, int64_t ldc, int64_t ncols) {
  __m256 acc0[MR];
  __m256 acc1[MR];
  if (first) {
    const __m256 b0 = _mm256_loadu_ps(bias);
    const __m256 b1 = _mm256_loadu_ps(bias + 8);
    for (int r = 0; r < MR; ++r) {
      acc0[r] = b0;
      acc1[r] = b1;
    }
  } else if (ncols == kNr) {
    for (int r = 0; r < MR; ++r) {
      acc0[r] = _mm256_loadu_ps(c + r * ldc);
      acc1[r] = _mm256_loadu_ps(c + r * ldc + 8);
    }
  } else {
    alignas(32) float tmp[kNr];
    for (int r = 0; r < MR; ++r) {
      for (int64_t j = 0; j < kNr; ++j) tmp[j] = j < ncols ? c[r * ldc + j] : 0.0f;
      acc0[r] = _mm256_load_ps(tmp);
      acc1[r] = _mm256_load_ps(tmp + 8);
    }
  }
  for (int64_t p = 0; p < kc; ++p) {
    const __m256 b0 = _mm256_loadu_ps(b + p * kNr);
    const __m256 b1 = _mm256_loadu_ps(b + p * kNr + 8);
    for (int r = 0; r < MR; ++r) {
      const __m256 av = _mm256_broadcast_ss(a + r * lda + p);
      acc0[r] = _mm256_fmadd_ps(av, b0, acc0[r]);
      acc1[r] = _mm256_fmadd_ps(av, b1, acc1[r]);
    }
  }
  if (ncols == kNr) {
    for (int r = 0; r < MR; ++r) {
      _mm256_storeu_ps(c + r * ldc, acc0[r]);
      _mm256_storeu_ps(c + r * ldc + 8, acc1[r]);
    }
  } else {
    alignas(32) float tmp[kNr];
    for (int r = 0; r < MR; ++r) {
      _mm256_store_ps(tmp, acc0[r]);
      _mm256_store_ps(tmp + 8, acc1[r]);
      for (int64_t j = 0; j < ncols; ++j) c[r * ldc + j] = tmp[j];
    }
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
        Tile(Min(kMr, m - i), a + i * lda + k0, lda, b, kc, bias + col, k0 == 0, c + i * ldc + col,
             ldc, ncols);
      }
    }
    if (k == 0) break;
  }
}

}  // namespace posebench::nets::internal
