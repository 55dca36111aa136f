// The portable kernels of metrics/model_index_kernels.h: SSE2 (two doubles a lane) on x86-64,
// scalar elsewhere; and the run-time checks for the AVX2 and AVX-512 ones.
#include "metrics/model_index_kernels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace posebench::model_index_kernels {
namespace {

uint32_t FilterPortable(const double lo[3], const double hi[3], const double* q0, const double* q1,
                        const double* q2, const double* best, uint32_t m, double* s0, double* s1,
                        double* s2, double* sbest, uint32_t* active, double* others_max) {
  uint32_t count = 0;
  double others = 0.0;
  uint32_t k = 0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  const __m128d lo0 = _mm_set1_pd(lo[0]), hi0 = _mm_set1_pd(hi[0]);
  const __m128d lo1 = _mm_set1_pd(lo[1]), hi1 = _mm_set1_pd(hi[1]);
  const __m128d lo2 = _mm_set1_pd(lo[2]), hi2 = _mm_set1_pd(hi[2]);
  __m128d others_v = zero;
  for (; k + 2 <= m; k += 2) {
    const __m128d x0 = _mm_loadu_pd(q0 + k), x1 = _mm_loadu_pd(q1 + k);
    const __m128d x2 = _mm_loadu_pd(q2 + k);
    const __m128d d0 = _mm_max_pd(zero, _mm_max_pd(_mm_sub_pd(lo0, x0), _mm_sub_pd(x0, hi0)));
    const __m128d d1 = _mm_max_pd(zero, _mm_max_pd(_mm_sub_pd(lo1, x1), _mm_sub_pd(x1, hi1)));
    const __m128d d2 = _mm_max_pd(zero, _mm_max_pd(_mm_sub_pd(lo2, x2), _mm_sub_pd(x2, hi2)));
    const __m128d lower =
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(d0, d0), _mm_mul_pd(d1, d1)), _mm_mul_pd(d2, d2));
    const __m128d b = _mm_loadu_pd(best + k);
    const __m128d in = _mm_cmplt_pd(lower, b);
    others_v = _mm_max_pd(others_v, _mm_andnot_pd(in, b));
    int mask = _mm_movemask_pd(in);
    while (mask != 0) {
      const uint32_t i = k + static_cast<uint32_t>(__builtin_ctz(static_cast<unsigned>(mask)));
      mask &= mask - 1;
      s0[count] = q0[i];
      s1[count] = q1[i];
      s2[count] = q2[i];
      sbest[count] = best[i];
      active[count++] = i;
    }
  }
  double lanes[2];
  _mm_storeu_pd(lanes, others_v);
  others = std::max(lanes[0], lanes[1]);
#endif
  for (; k < m; ++k) {
    const double d0 = std::max(0.0, std::max(lo[0] - q0[k], q0[k] - hi[0]));
    const double d1 = std::max(0.0, std::max(lo[1] - q1[k], q1[k] - hi[1]));
    const double d2 = std::max(0.0, std::max(lo[2] - q2[k], q2[k] - hi[2]));
    if (d0 * d0 + d1 * d1 + d2 * d2 < best[k]) {
      s0[count] = q0[k];
      s1[count] = q1[k];
      s2[count] = q2[k];
      sbest[count] = best[k];
      active[count++] = k;
    } else {
      others = std::max(others, best[k]);
    }
  }
  *others_max = others;
  return count;
}

// One query at a time, two points a lane (measured faster than two queries a lane with SSE2's
// two lanes; docs/performance.md).
double ScanLeafPortable(const double* x0, const double* x1, const double* x2, uint32_t begin,
                        uint32_t end, const double* c0, const double* c1, const double* c2,
                        uint32_t count, double* best) {
  double largest = 0.0;
  for (uint32_t i = 0; i < count; ++i) {
    const double q0 = c0[i], q1 = c1[i], q2 = c2[i];
    double b = best[i];
    uint32_t j = begin;
#if defined(__SSE2__)
    const __m128d v0 = _mm_set1_pd(q0);
    const __m128d v1 = _mm_set1_pd(q1);
    const __m128d v2 = _mm_set1_pd(q2);
    __m128d m0 = _mm_set1_pd(b);
    __m128d m1 = m0;
    const auto dist2 = [&](uint32_t k) {
      const __m128d d0 = _mm_sub_pd(_mm_loadu_pd(x0 + k), v0);
      const __m128d d1 = _mm_sub_pd(_mm_loadu_pd(x1 + k), v1);
      const __m128d d2 = _mm_sub_pd(_mm_loadu_pd(x2 + k), v2);
      return _mm_add_pd(_mm_add_pd(_mm_mul_pd(d0, d0), _mm_mul_pd(d1, d1)), _mm_mul_pd(d2, d2));
    };
    for (; j + 4 <= end; j += 4) {
      m0 = _mm_min_pd(m0, dist2(j));
      m1 = _mm_min_pd(m1, dist2(j + 2));
    }
    if (j + 2 <= end) {
      m0 = _mm_min_pd(m0, dist2(j));
      j += 2;
    }
    m0 = _mm_min_pd(m0, m1);
    double lanes[2];
    _mm_storeu_pd(lanes, m0);
    b = std::min(lanes[0], lanes[1]);
#endif
    for (; j < end; ++j) {
      const double d0 = x0[j] - q0;
      const double d1 = x1[j] - q1;
      const double d2 = x2[j] - q2;
      b = std::min(b, d0 * d0 + d1 * d1 + d2 * d2);
    }
    best[i] = b;
    largest = std::max(largest, b);
  }
  return largest;
}

double MoveLeafPortable(const double* x0, const double* x1, const double* x2, uint32_t begin,
                        uint32_t m, const double r[12], double* q0, double* q1, double* q2,
                        double* best, double lo[3], double hi[3]) {
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -std::numeric_limits<double>::infinity();
  }
  double bound = 0.0;
  for (uint32_t k = 0; k < m; ++k) {
    const double p0 = x0[begin + k], p1 = x1[begin + k], p2 = x2[begin + k];
    q0[k] = r[0] * p0 + r[1] * p1 + r[2] * p2 + r[9];
    q1[k] = r[3] * p0 + r[4] * p1 + r[5] * p2 + r[10];
    q2[k] = r[6] * p0 + r[7] * p1 + r[8] * p2 + r[11];
    lo[0] = std::min(lo[0], q0[k]);
    lo[1] = std::min(lo[1], q1[k]);
    lo[2] = std::min(lo[2], q2[k]);
    hi[0] = std::max(hi[0], q0[k]);
    hi[1] = std::max(hi[1], q1[k]);
    hi[2] = std::max(hi[2], q2[k]);
    const double d0 = q0[k] - p0, d1 = q1[k] - p1, d2 = q2[k] - p2;
    best[k] = d0 * d0 + d1 * d1 + d2 * d2;
    bound = std::max(bound, best[k]);
  }
  for (uint32_t k = m; k % 4 != 0; ++k) {
    q0[k] = q1[k] = q2[k] = 0.0;
    best[k] = 0.0;
  }
  return bound;
}

void PointErrorsPortable(const double* p0, const double* p1, const double* p2, uint32_t n,
                         const double est[12], const double gt[12], const double camera[4],
                         double* add_sum, double* proj_sum) {
  double add = 0.0, proj = 0.0;
  for (uint32_t k = 0; k < n; ++k) {
    // Rows 0 and 1 summed left to right, row 2 as a0 + (a1 + a2): the order of Eigen's
    // Matrix3d * Vector3d in this build (two rows a packet, the third a scalar tail), so ADD
    // keeps the bits of the formula `((est * p) - (gt * p)).norm()` (pose_errors_test.cc).
    const double e0 = est[0] * p0[k] + est[1] * p1[k] + est[2] * p2[k] + est[9];
    const double e1 = est[3] * p0[k] + est[4] * p1[k] + est[5] * p2[k] + est[10];
    const double e2 = (est[6] * p0[k] + (est[7] * p1[k] + est[8] * p2[k])) + est[11];
    const double g0 = gt[0] * p0[k] + gt[1] * p1[k] + gt[2] * p2[k] + gt[9];
    const double g1 = gt[3] * p0[k] + gt[4] * p1[k] + gt[5] * p2[k] + gt[10];
    const double g2 = (gt[6] * p0[k] + (gt[7] * p1[k] + gt[8] * p2[k])) + gt[11];
    const double d0 = e0 - g0, d1 = e1 - g1, d2 = e2 - g2;
    add += std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    const double du = (camera[0] * e0 / e2 + camera[2]) - (camera[0] * g0 / g2 + camera[2]);
    const double dv = (camera[1] * e1 / e2 + camera[3]) - (camera[1] * g1 / g2 + camera[3]);
    proj += std::sqrt(du * du + dv * dv);
  }
  *add_sum = add;
  *proj_sum = proj;
}

void ScatterRootsPortable(const double* best, uint32_t m, const uint32_t* index, double* roots) {
  uint32_t k = 0;
#if defined(__SSE2__)
  for (; k + 2 <= m; k += 2) {
    double two[2];
    _mm_storeu_pd(two, _mm_sqrt_pd(_mm_loadu_pd(best + k)));
    roots[index[k]] = two[0];
    roots[index[k + 1]] = two[1];
  }
#endif
  for (; k < m; ++k) roots[index[k]] = std::sqrt(best[k]);
}

// One query at a time, in scalar code (the certified search is not tuned for SSE2's two lanes);
// the tagged distance as the vector versions put it (model_index_kernels.h).
double ScanSecondPortable(const double* x0, const double* x1, const double* x2, const double*,
                          const uint64_t* positions, uint32_t begin, uint32_t end, const double* c0,
                          const double* c1, const double* c2, const uint32_t* active,
                          uint32_t count, double* b1, double* b2, double* w, double wa, double wb,
                          uint64_t tag) {
  double largest = 0.0;
  for (uint32_t i = 0; i < count; ++i) {
    const double q0 = c0[i], q1 = c1[i], q2 = c2[i];
    const uint32_t a = active == nullptr ? i : active[i];
    double first = b1[a], second = b2[a];
    for (uint32_t j = begin; j < end; ++j) {
      const double d0 = x0[j] - q0;
      const double d1 = x1[j] - q1;
      const double d2 = x2[j] - q2;
      const double d = std::bit_cast<double>(
          (std::bit_cast<uint64_t>(d0 * d0 + d1 * d1 + d2 * d2) & ~tag) | positions[j]);
      second = std::min(second, std::max(first, d));
      first = std::min(first, d);
    }
    b1[a] = first;
    b2[a] = second;
    double threshold = wa * first + wb;
    if (w != nullptr) {
      threshold = std::min(w[a], threshold);
      w[a] = threshold;
    }
    largest = std::max(largest, threshold);
  }
  return largest;
}

}  // namespace

void SortKeysByInsertion(const uint64_t* keys, uint32_t n, uint64_t* out) {
  for (uint32_t i = 0; i < n; ++i) {
    const uint64_t key = keys[i];
    uint32_t j = i;
    for (; j > 0 && out[j - 1] > key; --j) out[j] = out[j - 1];
    out[j] = key;
  }
}

const Kernels& PortableKernels() {
#if defined(__SSE2__)
  static constexpr const char* kName = "sse2";
#else
  static constexpr const char* kName = "scalar";
#endif
  static constexpr Kernels kKernels{kName,
                                    nullptr,  // the portable kernels walk the tree
                                    &FilterPortable,
                                    &ScanLeafPortable,
                                    &MoveLeafPortable,
                                    &PointErrorsPortable,
                                    &ScatterRootsPortable,
                                    &SortKeysByInsertion,
                                    nullptr,  // the certified search walks the tree too
                                    &ScanSecondPortable};
  return kKernels;
}

bool Avx2Supported() {
#if defined(POSEBENCH_HAVE_AVX2_KERNELS)
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported;
#else
  return false;
#endif
}

#if !defined(POSEBENCH_HAVE_AVX2_KERNELS)
const Kernels& Avx2Kernels() { return PortableKernels(); }
#endif

bool Avx512Supported() {
#if defined(POSEBENCH_HAVE_AVX512_KERNELS)
  static const bool supported =
      Avx2Supported() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return supported;
#else
  return false;
#endif
}

#if !defined(POSEBENCH_HAVE_AVX512_KERNELS)
const Kernels& Avx512Kernels() { return PortableKernels(); }
#endif

}  // namespace posebench::model_index_kernels
