// The AVX-512 kernels of metrics/model_index_kernels.h: eight doubles a lane, the array tails
// (lengths are multiples of 4, not of 8) under masks. Compiled with -mavx512f -mavx512vl -mavx2
// -mfma, and like all of metrics/ with -ffp-contract=off (metrics/CMakeLists.txt); like the AVX2
// file it holds intrinsics and plain C++ only, no inline function or template shared with other
// translation units (see the header). Per lane these are the AVX2 kernels' operations; a masked-off
// lane is never stored.
//
// GCC 12's AVX-512 intrinsics pass _mm512_undefined_pd() (a self-initialised variable) to their
// builtins, which -Wuninitialized reports wherever they are inlined (GCC bug 105593); the
// values are never read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include "metrics/model_index_kernels.h"

namespace posebench::model_index_kernels {
namespace {

// The lanes of [k, k + 8) below n.
inline __mmask8 TailMask(uint32_t k, uint32_t n) {
  return n - k >= 8 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << (n - k)) - 1u);
}

// The first `count` lanes.
inline __mmask8 FirstLanes(int count) { return static_cast<__mmask8>((1u << count) - 1u); }

// Squared distance from the boxes [lo, hi] (eight lanes) to the box [blo, bhi].
inline __m512d BoxBoxDist2(__m512d lo0, __m512d lo1, __m512d lo2, __m512d hi0, __m512d hi1,
                           __m512d hi2, __m512d blo0, __m512d blo1, __m512d blo2, __m512d bhi0,
                           __m512d bhi1, __m512d bhi2) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d d0 =
      _mm512_max_pd(zero, _mm512_max_pd(_mm512_sub_pd(lo0, bhi0), _mm512_sub_pd(blo0, hi0)));
  const __m512d d1 =
      _mm512_max_pd(zero, _mm512_max_pd(_mm512_sub_pd(lo1, bhi1), _mm512_sub_pd(blo1, hi1)));
  const __m512d d2 =
      _mm512_max_pd(zero, _mm512_max_pd(_mm512_sub_pd(lo2, bhi2), _mm512_sub_pd(blo2, hi2)));
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                       _mm512_mul_pd(d2, d2));
}

// FilterFn with the queries' bests (or thresholds) from threshold(k, tail), the eight at k with
// the lanes of `tail`, and sbest stored unless it is nullptr (FilterAvx512 and the certified
// search's FilterSecondAvx512).
template <typename Threshold>
[[gnu::always_inline]] inline uint32_t FilterWith(const double lo[3], const double hi[3],
                                                  const double* q0, const double* q1,
                                                  const double* q2, Threshold threshold, uint32_t m,
                                                  double* s0, double* s1, double* s2, double* sbest,
                                                  uint32_t* active, double* others_max) {
  const __m512d lo0 = _mm512_set1_pd(lo[0]), hi0 = _mm512_set1_pd(hi[0]);
  const __m512d lo1 = _mm512_set1_pd(lo[1]), hi1 = _mm512_set1_pd(hi[1]);
  const __m512d lo2 = _mm512_set1_pd(lo[2]), hi2 = _mm512_set1_pd(hi[2]);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  __m512d others_v = _mm512_setzero_pd();
  // First the mask of every group of eight queries (most visits keep none: docs/performance.md,
  // "Sixth pass on issue 12"), then only if some query is kept, the kept lanes compressed to the
  // front, in order, and only they stored. m <= 1024 (ModelIndexOptions.leaf_size).
  __mmask8 masks[1024 / 8];
  unsigned any = 0;
  for (uint32_t k = 0; k < m; k += 8) {
    const __mmask8 tail = TailMask(k, m);
    const __m512d x0 = _mm512_maskz_loadu_pd(tail, q0 + k);
    const __m512d x1 = _mm512_maskz_loadu_pd(tail, q1 + k);
    const __m512d x2 = _mm512_maskz_loadu_pd(tail, q2 + k);
    // The point as a box of its own, as in the AVX2 filter. Lanes past m load best 0: never kept.
    const __m512d lower = BoxBoxDist2(lo0, lo1, lo2, hi0, hi1, hi2, x0, x1, x2, x0, x1, x2);
    const __m512d b = threshold(k, tail);
    const __mmask8 in = _mm512_cmp_pd_mask(lower, b, _CMP_LT_OQ);
    others_v = _mm512_max_pd(others_v, _mm512_maskz_mov_pd(static_cast<__mmask8>(~in), b));
    masks[k / 8] = in;
    any |= in;
  }
  uint32_t count = 0;
  for (uint32_t k = 0; any != 0 && k < m; k += 8) {
    const __mmask8 in = masks[k / 8];
    if (in == 0) continue;
    const int kept = __builtin_popcount(static_cast<unsigned>(in));
    const __mmask8 store = FirstLanes(kept);
    const auto compact = [&](const double* v, double* out) {
      _mm512_mask_storeu_pd(out + count, store,
                            _mm512_maskz_compress_pd(in, _mm512_maskz_loadu_pd(in, v + k)));
    };
    compact(q0, s0);
    compact(q1, s1);
    compact(q2, s2);
    if (sbest != nullptr) {
      _mm512_mask_storeu_pd(sbest + count, store,
                            _mm512_maskz_compress_pd(in, threshold(k, TailMask(k, m))));
    }
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lane);
    _mm256_mask_storeu_epi32(active + count, store, _mm256_maskz_compress_epi32(in, index));
    count += static_cast<uint32_t>(kept);
  }
  *others_max = _mm512_reduce_max_pd(others_v);
  return count;
}

[[gnu::always_inline]] inline uint32_t FilterAvx512(const double lo[3], const double hi[3],
                                                    const double* q0, const double* q1,
                                                    const double* q2, const double* best,
                                                    uint32_t m, double* s0, double* s1, double* s2,
                                                    double* sbest, uint32_t* active,
                                                    double* others_max) {
  const auto threshold = [&](uint32_t k, __mmask8 tail) {
    return _mm512_maskz_loadu_pd(tail, best + k);
  };
  return FilterWith(lo, hi, q0, q1, q2, threshold, m, s0, s1, s2, sbest, active, others_max);
}

// The certified search's filter (FlatPassSecond): FilterFn for the m queries (any count) with
// the thresholds W(b1[k]) = wa b1[k] + wb, 0 past m; no thresholds stored.
[[gnu::always_inline]] inline uint32_t FilterSecondAvx512(const double lo[3], const double hi[3],
                                                          const double* q0, const double* q1,
                                                          const double* q2, const double* b1,
                                                          double wa, double wb, uint32_t m,
                                                          double* s0, double* s1, double* s2,
                                                          uint32_t* active, double* others_max) {
  const __m512d vwa = _mm512_set1_pd(wa), vwb = _mm512_set1_pd(wb);
  const auto threshold = [&](uint32_t k, __mmask8 tail) {
    return _mm512_maskz_mov_pd(tail,
                               _mm512_fmadd_pd(vwa, _mm512_maskz_loadu_pd(tail, b1 + k), vwb));
  };
  return FilterWith(lo, hi, q0, q1, q2, threshold, m, s0, s1, s2, nullptr, active, others_max);
}

[[gnu::always_inline]] inline double ScanLeafAvx512(const double* x0, const double* x1,
                                                    const double* x2, uint32_t begin, uint32_t end,
                                                    const double* c0, const double* c1,
                                                    const double* c2, uint32_t count,
                                                    double* best) {
  // Eight queries a lane, every point of the leaf broadcast against them; then the last few
  // queries (fewer than eight) either as one more such group, its lanes past `count` (rounded
  // up to 4) loading best 0, which no distance lowers, and not stored, or one at a time against
  // eight points a lane, whichever takes fewer vector steps: a group costs one step a point, a
  // single query one step per eight points and about two for its horizontal minimum.
  const uint32_t points = end - begin;
  const uint32_t lanes = (count + 3) & ~uint32_t{3};
  const uint32_t rest = count & 7u;
  const bool rest_alone = rest * ((points + 7) / 8 + 2) < points;
  const uint32_t grouped = rest_alone ? count - rest : lanes;
  __m512d largest = _mm512_setzero_pd();
  for (uint32_t i = 0; i < grouped; i += 8) {
    const __mmask8 tail = TailMask(i, grouped);
    const __m512d v0 = _mm512_maskz_loadu_pd(tail, c0 + i);
    const __m512d v1 = _mm512_maskz_loadu_pd(tail, c1 + i);
    const __m512d v2 = _mm512_maskz_loadu_pd(tail, c2 + i);
    __m512d b = _mm512_maskz_loadu_pd(tail, best + i);
    for (uint32_t j = begin; j < end; ++j) {
      const __m512d d0 = _mm512_sub_pd(_mm512_set1_pd(x0[j]), v0);
      const __m512d d1 = _mm512_sub_pd(_mm512_set1_pd(x1[j]), v1);
      const __m512d d2 = _mm512_sub_pd(_mm512_set1_pd(x2[j]), v2);
      b = _mm512_min_pd(b,
                        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                                      _mm512_mul_pd(d2, d2)));
    }
    _mm512_mask_storeu_pd(best + i, tail, b);
    largest = _mm512_max_pd(largest, b);
  }
  // The same operations per pair for the queries taken one at a time, eight points a lane; the
  // lanes of the last group past `end` keep the query's best: the minimum of the same distances,
  // so the same bits.
  const uint32_t full_end = begin + (points & ~uint32_t{7});
  const __mmask8 last = TailMask(full_end, end);
  for (uint32_t i = grouped; i < count; ++i) {
    const __m512d v0 = _mm512_set1_pd(c0[i]), v1 = _mm512_set1_pd(c1[i]);
    const __m512d v2 = _mm512_set1_pd(c2[i]);
    const auto dist2 = [&](uint32_t j, __mmask8 valid) {
      const __m512d d0 = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, x0 + j), v0);
      const __m512d d1 = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, x1 + j), v1);
      const __m512d d2 = _mm512_sub_pd(_mm512_maskz_loadu_pd(valid, x2 + j), v2);
      return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                           _mm512_mul_pd(d2, d2));
    };
    __m512d b = _mm512_set1_pd(best[i]);
    for (uint32_t j = begin; j < full_end; j += 8) {
      b = _mm512_min_pd(b, dist2(j, static_cast<__mmask8>(0xFF)));
    }
    if (full_end < end) b = _mm512_mask_min_pd(b, last, b, dist2(full_end, last));
    const double nearest = _mm512_reduce_min_pd(b);
    best[i] = nearest;
    largest = _mm512_max_pd(largest, _mm512_set1_pd(nearest));
  }
  return _mm512_reduce_max_pd(largest);
}

[[gnu::always_inline]] inline uint32_t LeafDistancesAvx512(const double* lo0, const double* lo1,
                                                           const double* lo2, const double* hi0,
                                                           const double* hi1, const double* hi2,
                                                           uint32_t nl, const double qlo[3],
                                                           const double qhi[3], const double c[3],
                                                           double* d, uint64_t* keys) {
  const __m512d qlo0 = _mm512_set1_pd(qlo[0]), qlo1 = _mm512_set1_pd(qlo[1]);
  const __m512d qlo2 = _mm512_set1_pd(qlo[2]), qhi0 = _mm512_set1_pd(qhi[0]);
  const __m512d qhi1 = _mm512_set1_pd(qhi[1]), qhi2 = _mm512_set1_pd(qhi[2]);
  const __m512d c0 = _mm512_set1_pd(c[0]), c1 = _mm512_set1_pd(c[1]);
  const __m512d c2 = _mm512_set1_pd(c[2]);
  const __m512i lane = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  // Keys are below 2^63 (a non-negative float's bits in the high half): signed minima order
  // them; lanes past nl keep INT64_MAX.
  __m512i smallest = _mm512_set1_epi64(INT64_MAX);
  for (uint32_t l = 0; l < nl; l += 8) {
    const __mmask8 tail = TailMask(l, nl);
    const __m512d l0 = _mm512_maskz_loadu_pd(tail, lo0 + l);
    const __m512d l1 = _mm512_maskz_loadu_pd(tail, lo1 + l);
    const __m512d l2 = _mm512_maskz_loadu_pd(tail, lo2 + l);
    const __m512d h0 = _mm512_maskz_loadu_pd(tail, hi0 + l);
    const __m512d h1 = _mm512_maskz_loadu_pd(tail, hi1 + l);
    const __m512d h2 = _mm512_maskz_loadu_pd(tail, hi2 + l);
    _mm512_mask_storeu_pd(d + l, tail,
                          BoxBoxDist2(l0, l1, l2, h0, h1, h2, qlo0, qlo1, qlo2, qhi0, qhi1, qhi2));
    const __m512d e = BoxBoxDist2(l0, l1, l2, h0, h1, h2, c0, c1, c2, c0, c1, c2);
    const __m256i e_bits = _mm256_castps_si256(_mm512_cvtpd_ps(e));
    const __m512i key =
        _mm512_or_si512(_mm512_slli_epi64(_mm512_cvtepu32_epi64(e_bits), 32),
                        _mm512_add_epi64(_mm512_set1_epi64(static_cast<int64_t>(l)), lane));
    _mm512_mask_storeu_epi64(keys + l, tail, key);
    smallest = _mm512_mask_min_epi64(smallest, tail, smallest, key);
  }
  return static_cast<uint32_t>(_mm512_reduce_min_epi64(smallest));
}

[[gnu::always_inline]] inline uint32_t SelectLeavesAvx512(const double* d, const uint64_t* keys,
                                                          uint32_t nl, double bound,
                                                          uint64_t* out) {
  const __m512d b = _mm512_set1_pd(bound);
  uint32_t count = 0;
  for (uint32_t l = 0; l < nl; l += 8) {
    const __mmask8 tail = TailMask(l, nl);
    const __mmask8 in =
        _mm512_mask_cmp_pd_mask(tail, _mm512_maskz_loadu_pd(tail, d + l), b, _CMP_LT_OQ);
    const __m512i key = _mm512_maskz_loadu_epi64(tail, keys + l);
    const int kept = __builtin_popcount(static_cast<unsigned>(in));
    _mm512_mask_storeu_epi64(out + count, FirstLanes(kept), _mm512_maskz_compress_epi64(in, key));
    count += static_cast<uint32_t>(kept);
  }
  return count;
}

[[gnu::always_inline]] inline double MoveLeafAvx512(const double* x0, const double* x1,
                                                    const double* x2, uint32_t begin, uint32_t m,
                                                    const double r[12], double* q0, double* q1,
                                                    double* q2, double* best, double lo[3],
                                                    double hi[3]) {
  // Eight points a lane, the operations of the AVX2 and portable versions (no FMA); the stores
  // cover m rounded up to 4, the lanes past m get best 0 and stay out of the box.
  const __m512d r0 = _mm512_set1_pd(r[0]), r1 = _mm512_set1_pd(r[1]), r2 = _mm512_set1_pd(r[2]);
  const __m512d r3 = _mm512_set1_pd(r[3]), r4 = _mm512_set1_pd(r[4]), r5 = _mm512_set1_pd(r[5]);
  const __m512d r6 = _mm512_set1_pd(r[6]), r7 = _mm512_set1_pd(r[7]), r8 = _mm512_set1_pd(r[8]);
  const __m512d t0 = _mm512_set1_pd(r[9]), t1 = _mm512_set1_pd(r[10]);
  const __m512d t2 = _mm512_set1_pd(r[11]);
  const __m512d inf = _mm512_set1_pd(__builtin_inf());
  const __m512d minus_inf = _mm512_sub_pd(_mm512_setzero_pd(), inf);
  __m512d lo0 = inf, lo1 = inf, lo2 = inf;
  __m512d hi0 = minus_inf, hi1 = minus_inf, hi2 = minus_inf;
  __m512d bound = _mm512_setzero_pd();
  const uint32_t m4 = (m + 3) & ~uint32_t{3};
  for (uint32_t k = 0; k < m4; k += 8) {
    const __mmask8 tail = TailMask(k, m4);
    const __mmask8 valid = TailMask(k, m);
    const __m512d p0 = _mm512_maskz_loadu_pd(tail, x0 + begin + k);
    const __m512d p1 = _mm512_maskz_loadu_pd(tail, x1 + begin + k);
    const __m512d p2 = _mm512_maskz_loadu_pd(tail, x2 + begin + k);
    const auto row = [&](__m512d a, __m512d b, __m512d c, __m512d t) {
      return _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(a, p0), _mm512_mul_pd(b, p1)),
                                         _mm512_mul_pd(c, p2)),
                           t);
    };
    const __m512d v0 = row(r0, r1, r2, t0), v1 = row(r3, r4, r5, t1), v2 = row(r6, r7, r8, t2);
    const __m512d d0 = _mm512_sub_pd(v0, p0), d1 = _mm512_sub_pd(v1, p1);
    const __m512d d2 = _mm512_sub_pd(v2, p2);
    const __m512d b = _mm512_maskz_mov_pd(
        valid, _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                             _mm512_mul_pd(d2, d2)));
    _mm512_mask_storeu_pd(q0 + k, tail, v0);
    _mm512_mask_storeu_pd(q1 + k, tail, v1);
    _mm512_mask_storeu_pd(q2 + k, tail, v2);
    _mm512_mask_storeu_pd(best + k, tail, b);
    bound = _mm512_max_pd(bound, b);
    lo0 = _mm512_mask_min_pd(lo0, valid, lo0, v0);
    lo1 = _mm512_mask_min_pd(lo1, valid, lo1, v1);
    lo2 = _mm512_mask_min_pd(lo2, valid, lo2, v2);
    hi0 = _mm512_mask_max_pd(hi0, valid, hi0, v0);
    hi1 = _mm512_mask_max_pd(hi1, valid, hi1, v1);
    hi2 = _mm512_mask_max_pd(hi2, valid, hi2, v2);
  }
  lo[0] = _mm512_reduce_min_pd(lo0);
  lo[1] = _mm512_reduce_min_pd(lo1);
  lo[2] = _mm512_reduce_min_pd(lo2);
  hi[0] = _mm512_reduce_max_pd(hi0);
  hi[1] = _mm512_reduce_max_pd(hi1);
  hi[2] = _mm512_reduce_max_pd(hi2);
  return _mm512_reduce_max_pd(bound);
}

void PointErrorsAvx512(const double* p0, const double* p1, const double* p2, uint32_t n,
                       const double est[12], const double gt[12], const double camera[4],
                       double* add_sum, double* proj_sum) {
  // The terms eight points a lane (the operations of the other versions, no FMA), summed in
  // order. Rows 0 and 1 left to right, row 2 as a0 + (a1 + a2) (see the header).
  const auto moved = [](const double* m, __m512d x, __m512d y, __m512d z, int row) {
    const __m512d a0 = _mm512_mul_pd(_mm512_set1_pd(m[3 * row]), x);
    const __m512d a1 = _mm512_mul_pd(_mm512_set1_pd(m[3 * row + 1]), y);
    const __m512d a2 = _mm512_mul_pd(_mm512_set1_pd(m[3 * row + 2]), z);
    const __m512d sum = row == 2 ? _mm512_add_pd(a0, _mm512_add_pd(a1, a2))
                                 : _mm512_add_pd(_mm512_add_pd(a0, a1), a2);
    return _mm512_add_pd(sum, _mm512_set1_pd(m[9 + row]));
  };
  const __m512d fx = _mm512_set1_pd(camera[0]), fy = _mm512_set1_pd(camera[1]);
  const __m512d cx = _mm512_set1_pd(camera[2]), cy = _mm512_set1_pd(camera[3]);
  // The sums run in order inside the loop (each group's terms added one by one), so their
  // dependent additions overlap the next groups' divisions and roots instead of following them.
  double add = 0.0, proj = 0.0;
  for (uint32_t k = 0; k < n; k += 8) {
    const __mmask8 tail = TailMask(k, n);
    const __m512d x = _mm512_maskz_loadu_pd(tail, p0 + k);
    const __m512d y = _mm512_maskz_loadu_pd(tail, p1 + k);
    const __m512d z = _mm512_maskz_loadu_pd(tail, p2 + k);
    const __m512d e0 = moved(est, x, y, z, 0), e1 = moved(est, x, y, z, 1);
    const __m512d e2 = moved(est, x, y, z, 2);
    const __m512d g0 = moved(gt, x, y, z, 0), g1 = moved(gt, x, y, z, 1);
    const __m512d g2 = moved(gt, x, y, z, 2);
    const __m512d d0 = _mm512_sub_pd(e0, g0), d1 = _mm512_sub_pd(e1, g1);
    const __m512d d2 = _mm512_sub_pd(e2, g2);
    double add_terms[8], proj_terms[8];
    _mm512_storeu_pd(add_terms, _mm512_sqrt_pd(_mm512_add_pd(
                                    _mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                                    _mm512_mul_pd(d2, d2))));
    const __m512d du = _mm512_sub_pd(_mm512_add_pd(_mm512_div_pd(_mm512_mul_pd(fx, e0), e2), cx),
                                     _mm512_add_pd(_mm512_div_pd(_mm512_mul_pd(fx, g0), g2), cx));
    const __m512d dv = _mm512_sub_pd(_mm512_add_pd(_mm512_div_pd(_mm512_mul_pd(fy, e1), e2), cy),
                                     _mm512_add_pd(_mm512_div_pd(_mm512_mul_pd(fy, g1), g2), cy));
    _mm512_storeu_pd(proj_terms,
                     _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(du, du), _mm512_mul_pd(dv, dv))));
    const uint32_t lanes = n - k < 8 ? n - k : 8;
    for (uint32_t i = 0; i < lanes; ++i) {
      add += add_terms[i];
      proj += proj_terms[i];
    }
  }
  *add_sum = add;
  *proj_sum = proj;
}

void ScatterRootsAvx512(const double* best, uint32_t m, const uint32_t* index, double* roots) {
  for (uint32_t k = 0; k < m; k += 8) {
    const __mmask8 tail = TailMask(k, m);
    const __m256i where = _mm256_maskz_loadu_epi32(tail, index + k);
    _mm512_mask_i32scatter_pd(roots, tail, where,
                              _mm512_sqrt_pd(_mm512_maskz_loadu_pd(tail, best + k)), 8);
  }
}

[[gnu::always_inline]] inline void SortKeysAvx512(const uint64_t* keys, uint32_t n, uint64_t* out) {
  if (n > 64) {
    SortKeysByInsertion(keys, n, out);
    return;
  }
  // Lanes past n hold UINT64_MAX, which no key is above.
  const uint32_t nv = (n + 7) / 8;
  __m512i v[8];
  for (uint32_t k = 0; k < nv; ++k) {
    v[k] = _mm512_mask_loadu_epi64(_mm512_set1_epi64(-1), TailMask(8 * k, n), keys + 8 * k);
  }
  for (uint32_t i = 0; i < n; ++i) {
    const __m512i key = _mm512_set1_epi64(static_cast<int64_t>(keys[i]));
    uint32_t rank = 0;
    for (uint32_t k = 0; k < nv; ++k) {
      rank += static_cast<uint32_t>(
          __builtin_popcount(static_cast<unsigned>(_mm512_cmplt_epu64_mask(v[k], key))));
    }
    out[rank] = keys[i];
  }
}

#include "metrics/model_index_scan_second_avx512.inc"

// The kernels the flat pass runs, inlined into it.
struct Avx512Ops {
  static constexpr auto move_leaf = &MoveLeafAvx512;
  static constexpr auto leaf_distances = &LeafDistancesAvx512;
  static constexpr auto select_leaves = &SelectLeavesAvx512;
  static constexpr auto scan_leaf = &ScanLeafAvx512;
  static constexpr auto sort_keys = &SortKeysAvx512;
  static constexpr auto filter = &FilterAvx512;
  static constexpr auto filter_second = &FilterSecondAvx512;
  static constexpr auto scatter_roots = &ScatterRootsAvx512;
  static constexpr auto scan_second = &ScanSecondAvx512;
  static constexpr auto camera_roots = &CameraRootsAvx512;
};

#include "metrics/model_index_flat_pass.inc"

}  // namespace

const Kernels& Avx512Kernels() {
  static constexpr Kernels kKernels{"avx512",
                                    &FlatPass<Avx512Ops>,
                                    &FilterAvx512,
                                    &ScanLeafAvx512,
                                    &MoveLeafAvx512,
                                    &PointErrorsAvx512,
                                    &ScatterRootsAvx512,
                                    &SortKeysAvx512,
                                    &FlatPassSecond<Avx512Ops>,
                                    &ScanSecondAvx512};
  return kKernels;
}

}  // namespace posebench::model_index_kernels
