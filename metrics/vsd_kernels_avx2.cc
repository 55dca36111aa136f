// The AVX2 version of VsdErrors' pixel pass (metrics/vsd_kernels.h): four pixels of a row at a
// time, each with the portable version's operations in their order (the distances in double,
// sqrt((a a + b b) + d d); the visibility difference in float; the error's thresholds), so the
// counts are the same. Compiled with -mavx2 and no contraction (metrics/CMakeLists.txt);
// intrinsics and plain C++ only, no inline function shared with other translation units.
#include <immintrin.h>

#include "metrics/vsd_kernels.h"

namespace posebench::vsd_kernels {

void PixelPassAvx2(const PixelPass& p, int64_t* hist, int64_t* union_count) {
  const int64_t nth = static_cast<int64_t>(p.n_thresholds);
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m128 delta = _mm_set1_ps(p.delta);
  const __m256i outside = _mm256_set1_epi64x(nth + 1), scratch = _mm256_set1_epi64x(nth + 2);
  const __m256d diameter = _mm256_set1_pd(p.diameter);
  int64_t union_n = 0;
  // One histogram per lane (summed at the end), so that four pixels of one bucket do not wait on
  // each other's increments; the callers' histogram itself where the buckets do not fit.
  constexpr size_t kLocal = 64;
  const size_t n_buckets = p.n_thresholds + 3;
  int64_t local[4][kLocal];
  const bool split = n_buckets <= kLocal;
  int64_t* h[4] = {hist, hist, hist, hist};
  if (split) {
    for (int l = 0; l < 4; ++l) {
      for (size_t k = 0; k < n_buckets; ++k) local[l][k] = 0;
      h[l] = local[l];
    }
  }
  for (int y = p.y1; y <= p.y2; ++y) {
    const double pre_y_s = (y - p.cy) / p.fy;
    const __m256d pre_y = _mm256_set1_pd(pre_y_s);
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(p.width);
    int x = p.x1;
    for (; x + 3 <= p.x2; x += 4) {
      const __m128 de_f = _mm_loadu_ps(p.est + row + x), dg_f = _mm_loadu_ps(p.gt + row + x);
      const __m128 empty_f =
          _mm_and_ps(_mm_cmpeq_ps(de_f, _mm_setzero_ps()), _mm_cmpeq_ps(dg_f, _mm_setzero_ps()));
      if (_mm_movemask_ps(empty_f) == 0xf) continue;  // both distances 0: in neither mask
      const __m256d pre_x = _mm256_loadu_pd(p.pre_x + x);
      const auto distance = [&](__m128 depth) {
        const __m256d d = _mm256_cvtps_pd(depth);
        const __m256d a = _mm256_mul_pd(pre_x, d), b = _mm256_mul_pd(pre_y, d);
        return _mm256_sqrt_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b)),
                                            _mm256_mul_pd(d, d)));
      };
      const __m256d dist_test = distance(_mm_loadu_ps(p.test + row + x));
      const __m256d dist_gt = distance(dg_f), dist_est = distance(de_f);
      const __m128 test_f = _mm256_cvtpd_ps(dist_test);
      const __m256d test_zero = _mm256_cmp_pd(dist_test, zero, _CMP_EQ_OQ);
      const auto visible = [&](__m256d dist_model) {
        const __m128 close_f =
            _mm_cmp_ps(_mm_sub_ps(_mm256_cvtpd_ps(dist_model), test_f), delta, _CMP_LE_OQ);
        const __m256d close = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_castps_si128(close_f)));
        return _mm256_and_pd(_mm256_or_pd(close, test_zero),
                             _mm256_cmp_pd(dist_model, zero, _CMP_GT_OQ));
      };
      const __m256d visib_gt = visible(dist_gt);
      const __m256d visib_est = _mm256_or_pd(
          visible(dist_est), _mm256_and_pd(visib_gt, _mm256_cmp_pd(dist_est, zero, _CMP_GT_OQ)));
      const __m256d empty = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_castps_si128(empty_f)));
      const __m256d in_union = _mm256_andnot_pd(empty, _mm256_or_pd(visib_gt, visib_est));
      union_n += __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(in_union)));
      __m256d e = _mm256_andnot_pd(sign, _mm256_sub_pd(dist_gt, dist_est));
      if (p.divide) e = _mm256_div_pd(e, diameter);
      __m256i j = _mm256_setzero_si256();
      for (int64_t k = 0; k < nth; ++k) {
        const __m256d reach = _mm256_cmp_pd(e, _mm256_set1_pd(p.thresholds[k]), _CMP_GE_OQ);
        j = _mm256_sub_epi64(j, _mm256_castpd_si256(reach));
      }
      const __m256d inter = _mm256_and_pd(visib_gt, visib_est);
      __m256i bucket = _mm256_castpd_si256(
          _mm256_blendv_pd(_mm256_castsi256_pd(outside), _mm256_castsi256_pd(j), inter));
      bucket = _mm256_castpd_si256(
          _mm256_blendv_pd(_mm256_castsi256_pd(bucket), _mm256_castsi256_pd(scratch), empty));
      alignas(32) int64_t b[4];
      _mm256_store_si256(reinterpret_cast<__m256i*>(b), bucket);
      ++h[0][b[0]];
      ++h[1][b[1]];
      ++h[2][b[2]];
      ++h[3][b[3]];
    }
    if (x <= p.x2) {  // the row's last one to three pixels
      PixelPass tail = p;
      tail.x1 = x;
      tail.y1 = tail.y2 = y;
      PixelPassPortable(tail, hist, &union_n);
    }
  }
  if (split) {
    for (size_t k = 0; k < n_buckets; ++k)
      hist[k] += (local[0][k] + local[1][k]) + (local[2][k] + local[3][k]);
  }
  *union_count += union_n;
}

}  // namespace posebench::vsd_kernels
