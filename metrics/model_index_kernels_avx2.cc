// The AVX2 kernels of metrics/model_index_kernels.h: four doubles a lane. Compiled with -mavx2
// -mfma -ffp-contract=off (metrics/CMakeLists.txt); holds intrinsics and plain C++ only, no
// inline function or template shared with other translation units (see the header), which is
// why it writes its own min/max below instead of std::min.
#include <immintrin.h>

#include "metrics/model_index_kernels.h"

namespace posebench::model_index_kernels {
namespace {

// For each 4-bit mask of kept lanes: the kept lanes' indices first, in order (kLanes), and the
// same as a permutation of eight 32-bit halves (kCompact: lane i = halves 2i, 2i + 1).
struct alignas(32) CompactTable {
  int32_t halves[16][8];
  int32_t lanes[16][4];
};
constexpr CompactTable MakeCompactTable() {
  CompactTable t{};
  for (int mask = 0; mask < 16; ++mask) {
    int n = 0;
    for (int lane = 0; lane < 4; ++lane) {
      if ((mask >> lane & 1) == 0) continue;
      t.lanes[mask][n] = lane;
      t.halves[mask][2 * n] = 2 * lane;
      t.halves[mask][2 * n + 1] = 2 * lane + 1;
      ++n;
    }
  }
  return t;
}
alignas(32) constexpr CompactTable kTable = MakeCompactTable();
constexpr const int32_t (&kCompact)[16][8] = kTable.halves;
constexpr const int32_t (&kLanes)[16][4] = kTable.lanes;

// The largest and the smallest of the four lanes (exact: no rounding; the values are never NaN).
inline double LargestLane(__m256d v) {
  double lanes[4];
  _mm256_storeu_pd(lanes, v);
  double result = lanes[0];
  for (int i = 1; i < 4; ++i) result = lanes[i] > result ? lanes[i] : result;
  return result;
}
inline double SmallestLane(__m256d v) {
  double lanes[4];
  _mm256_storeu_pd(lanes, v);
  double result = lanes[0];
  for (int i = 1; i < 4; ++i) result = lanes[i] < result ? lanes[i] : result;
  return result;
}

// Squared distance from the boxes [lo, hi] (four lanes) to the box [blo, bhi].
inline __m256d BoxBoxDist2(__m256d lo0, __m256d lo1, __m256d lo2, __m256d hi0, __m256d hi1,
                           __m256d hi2, __m256d blo0, __m256d blo1, __m256d blo2, __m256d bhi0,
                           __m256d bhi1, __m256d bhi2) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d d0 =
      _mm256_max_pd(zero, _mm256_max_pd(_mm256_sub_pd(lo0, bhi0), _mm256_sub_pd(blo0, hi0)));
  const __m256d d1 =
      _mm256_max_pd(zero, _mm256_max_pd(_mm256_sub_pd(lo1, bhi1), _mm256_sub_pd(blo1, hi1)));
  const __m256d d2 =
      _mm256_max_pd(zero, _mm256_max_pd(_mm256_sub_pd(lo2, bhi2), _mm256_sub_pd(blo2, hi2)));
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1)),
                       _mm256_mul_pd(d2, d2));
}

// FilterFn with the queries' bests (or thresholds) from threshold(k), four at k, and sbest
// stored unless it is nullptr (FilterAvx2 and the certified search's FilterSecondAvx2).
template <typename Threshold>
[[gnu::always_inline]] inline uint32_t FilterWith(const double lo[3], const double hi[3],
                                                  const double* q0, const double* q1,
                                                  const double* q2, Threshold threshold, uint32_t m,
                                                  double* s0, double* s1, double* s2, double* sbest,
                                                  uint32_t* active, double* others_max) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d lo0 = _mm256_set1_pd(lo[0]), hi0 = _mm256_set1_pd(hi[0]);
  const __m256d lo1 = _mm256_set1_pd(lo[1]), hi1 = _mm256_set1_pd(hi[1]);
  const __m256d lo2 = _mm256_set1_pd(lo[2]), hi2 = _mm256_set1_pd(hi[2]);
  __m256d others_v = zero;
  // First the mask of every group of four queries (most visits keep none: docs/performance.md,
  // "Sixth pass on issue 12"), then only if some query is kept, the compaction. m <= 1024
  // (ModelIndexOptions.leaf_size) and a multiple of 4.
  int masks[1024 / 4];
  int any = 0;
  for (uint32_t k = 0; k < m; k += 4) {
    const __m256d x0 = _mm256_loadu_pd(q0 + k), x1 = _mm256_loadu_pd(q1 + k);
    const __m256d x2 = _mm256_loadu_pd(q2 + k);
    // The point as a box of its own: max(0, lo - x, x - hi) per dimension, as for two boxes.
    const __m256d lower = BoxBoxDist2(lo0, lo1, lo2, hi0, hi1, hi2, x0, x1, x2, x0, x1, x2);
    const __m256d b = threshold(k);
    const __m256d in = _mm256_cmp_pd(lower, b, _CMP_LT_OQ);
    others_v = _mm256_max_pd(others_v, _mm256_andnot_pd(in, b));
    masks[k / 4] = _mm256_movemask_pd(in);
    any |= masks[k / 4];
  }
  *others_max = LargestLane(others_v);
  if (any == 0) return 0;
  uint32_t count = 0;
  for (uint32_t k = 0; k < m; k += 4) {
    // Branch-free compaction, in order: the kept lanes moved to the front (a permutation from
    // the table), four entries stored at `count` (the buffers hold m entries, and count <= k),
    // count advanced by the number kept. An empty mask (zero permutation) stores four entries
    // that the next group overwrites and advances by 0: no branch, which mispredicted as often
    // as the masks vary (docs/performance.md, "Third pass on issue 12").
    const int mask = masks[k / 4];
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompact[mask]));
    const auto compact = [&](__m256d v) {
      return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), perm));
    };
    _mm256_storeu_pd(s0 + count, compact(_mm256_loadu_pd(q0 + k)));
    _mm256_storeu_pd(s1 + count, compact(_mm256_loadu_pd(q1 + k)));
    _mm256_storeu_pd(s2 + count, compact(_mm256_loadu_pd(q2 + k)));
    if (sbest != nullptr) _mm256_storeu_pd(sbest + count, compact(threshold(k)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(active + count),
                     _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)),
                                   _mm_load_si128(reinterpret_cast<const __m128i*>(kLanes[mask]))));
    count += static_cast<uint32_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  return count;
}

[[gnu::always_inline]] inline uint32_t FilterAvx2(const double lo[3], const double hi[3],
                                                  const double* q0, const double* q1,
                                                  const double* q2, const double* best, uint32_t m,
                                                  double* s0, double* s1, double* s2, double* sbest,
                                                  uint32_t* active, double* others_max) {
  return FilterWith(
      lo, hi, q0, q1, q2, [&](uint32_t k) { return _mm256_loadu_pd(best + k); }, m, s0, s1, s2,
      sbest, active, others_max);
}

// The certified search's filter (FlatPassSecond): FilterFn for the m queries (any count) with
// the thresholds W(b1[k]) = wa b1[k] + wb, 0 past m; no thresholds stored.
[[gnu::always_inline]] inline uint32_t FilterSecondAvx2(const double lo[3], const double hi[3],
                                                        const double* q0, const double* q1,
                                                        const double* q2, const double* b1,
                                                        double wa, double wb, uint32_t m,
                                                        double* s0, double* s1, double* s2,
                                                        uint32_t* active, double* others_max) {
  const __m256d vwa = _mm256_set1_pd(wa), vwb = _mm256_set1_pd(wb);
  const __m256i lane = _mm256_setr_epi64x(0, 1, 2, 3);
  const auto threshold = [&](uint32_t k) {
    const __m256d valid = _mm256_castsi256_pd(
        _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<int64_t>(m) - k), lane));
    return _mm256_and_pd(_mm256_fmadd_pd(vwa, _mm256_loadu_pd(b1 + k), vwb), valid);
  };
  return FilterWith(lo, hi, q0, q1, q2, threshold, (m + 3) & ~uint32_t{3}, s0, s1, s2, nullptr,
                    active, others_max);
}

[[gnu::always_inline]] inline double ScanLeafAvx2(const double* x0, const double* x1,
                                                  const double* x2, uint32_t begin, uint32_t end,
                                                  const double* c0, const double* c1,
                                                  const double* c2, uint32_t count, double* best) {
  // Four queries a lane, every point of the leaf broadcast against them; then the last few
  // queries (fewer than four) either as one more such group (its padding lanes computed) or one
  // at a time against four points a lane, whichever takes fewer vector steps (as in the AVX-512
  // scan).
  const uint32_t points = end - begin;
  const uint32_t rest = count & 3u;
  const bool rest_alone = rest * ((points + 3) / 4 + 2) < points;
  const uint32_t grouped = rest_alone ? count - rest : (count + 3) & ~uint32_t{3};
  __m256d largest = _mm256_setzero_pd();
  for (uint32_t i = 0; i < grouped; i += 4) {
    const __m256d v0 = _mm256_loadu_pd(c0 + i), v1 = _mm256_loadu_pd(c1 + i);
    const __m256d v2 = _mm256_loadu_pd(c2 + i);
    __m256d b = _mm256_loadu_pd(best + i);
    for (uint32_t j = begin; j < end; ++j) {
      const __m256d d0 = _mm256_sub_pd(_mm256_broadcast_sd(x0 + j), v0);
      const __m256d d1 = _mm256_sub_pd(_mm256_broadcast_sd(x1 + j), v1);
      const __m256d d2 = _mm256_sub_pd(_mm256_broadcast_sd(x2 + j), v2);
      b = _mm256_min_pd(b,
                        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1)),
                                      _mm256_mul_pd(d2, d2)));
    }
    _mm256_storeu_pd(best + i, b);
    largest = _mm256_max_pd(largest, b);
  }
  // The lanes of the points' last group of four that lie past `end` (the arrays are readable up
  // to end + 3: see the header) are replaced by +inf before the minimum.
  const uint32_t full_end = begin + (points & ~uint32_t{3});
  const __m256d past = _mm256_castsi256_pd(_mm256_cmpgt_epi64(
      _mm256_setr_epi64x(1, 2, 3, 4), _mm256_set1_epi64x(static_cast<int64_t>(end - full_end))));
  const __m256d inf = _mm256_set1_pd(__builtin_inf());
  for (uint32_t i = grouped; i < count; ++i) {
    // The same operations per pair, four points a lane: the minimum of the same distances.
    const __m256d v0 = _mm256_set1_pd(c0[i]), v1 = _mm256_set1_pd(c1[i]);
    const __m256d v2 = _mm256_set1_pd(c2[i]);
    const auto dist2 = [&](uint32_t j) {
      const __m256d d0 = _mm256_sub_pd(_mm256_loadu_pd(x0 + j), v0);
      const __m256d d1 = _mm256_sub_pd(_mm256_loadu_pd(x1 + j), v1);
      const __m256d d2 = _mm256_sub_pd(_mm256_loadu_pd(x2 + j), v2);
      return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1)),
                           _mm256_mul_pd(d2, d2));
    };
    __m256d b = _mm256_set1_pd(best[i]);
    for (uint32_t j = begin; j < full_end; j += 4) b = _mm256_min_pd(b, dist2(j));
    if (full_end < end) b = _mm256_min_pd(b, _mm256_blendv_pd(dist2(full_end), inf, past));
    const double nearest = SmallestLane(b);
    best[i] = nearest;
    largest = _mm256_max_pd(largest, _mm256_set1_pd(nearest));
  }
  return LargestLane(largest);
}

[[gnu::always_inline]] inline uint32_t LeafDistancesAvx2(const double* lo0, const double* lo1,
                                                         const double* lo2, const double* hi0,
                                                         const double* hi1, const double* hi2,
                                                         uint32_t nl, const double qlo[3],
                                                         const double qhi[3], const double c[3],
                                                         double* d, uint64_t* keys) {
  const __m256d qlo0 = _mm256_set1_pd(qlo[0]), qlo1 = _mm256_set1_pd(qlo[1]);
  const __m256d qlo2 = _mm256_set1_pd(qlo[2]), qhi0 = _mm256_set1_pd(qhi[0]);
  const __m256d qhi1 = _mm256_set1_pd(qhi[1]), qhi2 = _mm256_set1_pd(qhi[2]);
  const __m256d c0 = _mm256_set1_pd(c[0]), c1 = _mm256_set1_pd(c[1]), c2 = _mm256_set1_pd(c[2]);
  // Keys are below 2^63 (a non-negative float's bits in the high half), so signed compares
  // order them.
  __m256i smallest = _mm256_set1_epi64x(INT64_MAX);
  for (uint32_t l = 0; l < nl; l += 4) {  // nl is a multiple of 4
    const __m256d l0 = _mm256_loadu_pd(lo0 + l), l1 = _mm256_loadu_pd(lo1 + l);
    const __m256d l2 = _mm256_loadu_pd(lo2 + l), h0 = _mm256_loadu_pd(hi0 + l);
    const __m256d h1 = _mm256_loadu_pd(hi1 + l), h2 = _mm256_loadu_pd(hi2 + l);
    _mm256_storeu_pd(d + l,
                     BoxBoxDist2(l0, l1, l2, h0, h1, h2, qlo0, qlo1, qlo2, qhi0, qhi1, qhi2));
    const __m256d e = BoxBoxDist2(l0, l1, l2, h0, h1, h2, c0, c1, c2, c0, c1, c2);
    const __m128i e_bits = _mm_castps_si128(_mm256_cvtpd_ps(e));
    const __m256i key =
        _mm256_or_si256(_mm256_slli_epi64(_mm256_cvtepu32_epi64(e_bits), 32),
                        _mm256_add_epi64(_mm256_set1_epi64x(l), _mm256_set_epi64x(3, 2, 1, 0)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + l), key);
    smallest = _mm256_blendv_epi8(smallest, key, _mm256_cmpgt_epi64(smallest, key));
  }
  alignas(32) int64_t lanes[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), smallest);
  int64_t result = lanes[0];
  for (int i = 1; i < 4; ++i) result = lanes[i] < result ? lanes[i] : result;
  return static_cast<uint32_t>(result);
}

[[gnu::always_inline]] inline uint32_t SelectLeavesAvx2(const double* d, const uint64_t* keys,
                                                        uint32_t nl, double bound, uint64_t* out) {
  const __m256d b = _mm256_set1_pd(bound);
  uint32_t count = 0;
  for (uint32_t l = 0; l < nl; l += 4) {
    const int mask = _mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(d + l), b, _CMP_LT_OQ));
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompact[mask]));
    const __m256i key = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + l));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + count),
                        _mm256_permutevar8x32_epi32(key, perm));
    count += static_cast<uint32_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  return count;
}

[[gnu::always_inline]] inline double MoveLeafAvx2(const double* x0, const double* x1,
                                                  const double* x2, uint32_t begin, uint32_t m,
                                                  const double r[12], double* q0, double* q1,
                                                  double* q2, double* best, double lo[3],
                                                  double hi[3]) {
  // Four points a lane, the same operations in the same order as the portable version (no FMA).
  const __m256d r0 = _mm256_set1_pd(r[0]), r1 = _mm256_set1_pd(r[1]), r2 = _mm256_set1_pd(r[2]);
  const __m256d r3 = _mm256_set1_pd(r[3]), r4 = _mm256_set1_pd(r[4]), r5 = _mm256_set1_pd(r[5]);
  const __m256d r6 = _mm256_set1_pd(r[6]), r7 = _mm256_set1_pd(r[7]), r8 = _mm256_set1_pd(r[8]);
  const __m256d t0 = _mm256_set1_pd(r[9]), t1 = _mm256_set1_pd(r[10]);
  const __m256d t2 = _mm256_set1_pd(r[11]);
  const __m256d inf = _mm256_set1_pd(__builtin_inf());
  __m256d lo0 = inf, lo1 = inf, lo2 = inf;
  const __m256d minus_inf = _mm256_sub_pd(_mm256_setzero_pd(), inf);
  __m256d hi0 = minus_inf, hi1 = hi0, hi2 = hi0;
  __m256d bound = _mm256_setzero_pd();
  const __m256d lane = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  for (uint32_t k = 0; k < m; k += 4) {
    const __m256d p0 = _mm256_loadu_pd(x0 + begin + k), p1 = _mm256_loadu_pd(x1 + begin + k);
    const __m256d p2 = _mm256_loadu_pd(x2 + begin + k);
    const auto row = [&](__m256d a, __m256d b, __m256d c, __m256d t) {
      return _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a, p0), _mm256_mul_pd(b, p1)),
                                         _mm256_mul_pd(c, p2)),
                           t);
    };
    const __m256d v0 = row(r0, r1, r2, t0), v1 = row(r3, r4, r5, t1), v2 = row(r6, r7, r8, t2);
    const __m256d d0 = _mm256_sub_pd(v0, p0), d1 = _mm256_sub_pd(v1, p1);
    const __m256d d2 = _mm256_sub_pd(v2, p2);
    __m256d b = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1)),
                              _mm256_mul_pd(d2, d2));
    // Lanes past m: best 0, and left out of the box.
    const __m256d valid = _mm256_cmp_pd(_mm256_add_pd(_mm256_set1_pd(static_cast<double>(k)), lane),
                                        _mm256_set1_pd(static_cast<double>(m)), _CMP_LT_OQ);
    b = _mm256_and_pd(b, valid);
    _mm256_storeu_pd(q0 + k, v0);
    _mm256_storeu_pd(q1 + k, v1);
    _mm256_storeu_pd(q2 + k, v2);
    _mm256_storeu_pd(best + k, b);
    bound = _mm256_max_pd(bound, b);
    lo0 = _mm256_min_pd(lo0, _mm256_blendv_pd(inf, v0, valid));
    lo1 = _mm256_min_pd(lo1, _mm256_blendv_pd(inf, v1, valid));
    lo2 = _mm256_min_pd(lo2, _mm256_blendv_pd(inf, v2, valid));
    hi0 = _mm256_max_pd(hi0, _mm256_blendv_pd(minus_inf, v0, valid));
    hi1 = _mm256_max_pd(hi1, _mm256_blendv_pd(minus_inf, v1, valid));
    hi2 = _mm256_max_pd(hi2, _mm256_blendv_pd(minus_inf, v2, valid));
  }
  lo[0] = SmallestLane(lo0);
  lo[1] = SmallestLane(lo1);
  lo[2] = SmallestLane(lo2);
  hi[0] = LargestLane(hi0);
  hi[1] = LargestLane(hi1);
  hi[2] = LargestLane(hi2);
  return LargestLane(bound);
}

void PointErrorsAvx2(const double* p0, const double* p1, const double* p2, uint32_t n,
                     const double est[12], const double gt[12], const double camera[4],
                     double* add_sum, double* proj_sum) {
  // The terms four points a lane (the same operations as the portable version, no FMA), summed
  // in order. Rows 0 and 1 left to right, row 2 as a0 + (a1 + a2) (see the header).
  const auto moved = [](const double* m, __m256d x, __m256d y, __m256d z, int row) {
    const __m256d a0 = _mm256_mul_pd(_mm256_set1_pd(m[3 * row]), x);
    const __m256d a1 = _mm256_mul_pd(_mm256_set1_pd(m[3 * row + 1]), y);
    const __m256d a2 = _mm256_mul_pd(_mm256_set1_pd(m[3 * row + 2]), z);
    const __m256d sum = row == 2 ? _mm256_add_pd(a0, _mm256_add_pd(a1, a2))
                                 : _mm256_add_pd(_mm256_add_pd(a0, a1), a2);
    return _mm256_add_pd(sum, _mm256_set1_pd(m[9 + row]));
  };
  const __m256d fx = _mm256_set1_pd(camera[0]), fy = _mm256_set1_pd(camera[1]);
  const __m256d cx = _mm256_set1_pd(camera[2]), cy = _mm256_set1_pd(camera[3]);
  // The sums run in order inside the loop (each group's terms added one by one), so their
  // dependent additions overlap the next groups' divisions and roots instead of following them.
  const uint32_t n4 = (n + 3) & ~uint32_t{3};
  double add = 0.0, proj = 0.0;
  for (uint32_t k = 0; k < n4; k += 4) {
    const __m256d x = _mm256_loadu_pd(p0 + k), y = _mm256_loadu_pd(p1 + k);
    const __m256d z = _mm256_loadu_pd(p2 + k);
    const __m256d e0 = moved(est, x, y, z, 0), e1 = moved(est, x, y, z, 1);
    const __m256d e2 = moved(est, x, y, z, 2);
    const __m256d g0 = moved(gt, x, y, z, 0), g1 = moved(gt, x, y, z, 1);
    const __m256d g2 = moved(gt, x, y, z, 2);
    const __m256d d0 = _mm256_sub_pd(e0, g0), d1 = _mm256_sub_pd(e1, g1);
    const __m256d d2 = _mm256_sub_pd(e2, g2);
    double add_terms[4], proj_terms[4];
    _mm256_storeu_pd(add_terms, _mm256_sqrt_pd(_mm256_add_pd(
                                    _mm256_add_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1)),
                                    _mm256_mul_pd(d2, d2))));
    const __m256d du = _mm256_sub_pd(_mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(fx, e0), e2), cx),
                                     _mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(fx, g0), g2), cx));
    const __m256d dv = _mm256_sub_pd(_mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(fy, e1), e2), cy),
                                     _mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(fy, g1), g2), cy));
    _mm256_storeu_pd(proj_terms,
                     _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(du, du), _mm256_mul_pd(dv, dv))));
    const uint32_t lanes = n - k < 4 ? n - k : 4;
    for (uint32_t i = 0; i < lanes; ++i) {
      add += add_terms[i];
      proj += proj_terms[i];
    }
  }
  *add_sum = add;
  *proj_sum = proj;
}

[[gnu::always_inline]] inline void ScatterRootsAvx2(const double* best, uint32_t m,
                                                    const uint32_t* index, double* roots) {
  uint32_t k = 0;
  for (; k + 4 <= m; k += 4) {
    double four[4];
    _mm256_storeu_pd(four, _mm256_sqrt_pd(_mm256_loadu_pd(best + k)));
    for (uint32_t i = 0; i < 4; ++i) roots[index[k + i]] = four[i];
  }
  for (; k < m; ++k) {
    roots[index[k]] = _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(best[k])));
  }
}

[[gnu::always_inline]] inline void SortKeysAvx2(const uint64_t* keys, uint32_t n, uint64_t* out) {
  if (n > 64) {
    SortKeysByInsertion(keys, n, out);
    return;
  }
  // Padded with INT64_MAX, which no key is above (keys are below 2^63: signed compares order
  // them).
  alignas(32) int64_t padded[64];
  const uint32_t nv = (n + 3) / 4;
  for (uint32_t k = 0; k < 4 * nv; ++k) {
    padded[k] = k < n ? static_cast<int64_t>(keys[k]) : INT64_MAX;
  }
  __m256i v[16];
  for (uint32_t k = 0; k < nv; ++k) {
    v[k] = _mm256_load_si256(reinterpret_cast<const __m256i*>(padded + 4 * k));
  }
  for (uint32_t i = 0; i < n; ++i) {
    const __m256i key = _mm256_set1_epi64x(static_cast<int64_t>(keys[i]));
    uint32_t rank = 0;
    for (uint32_t k = 0; k < nv; ++k) {
      rank += static_cast<uint32_t>(__builtin_popcount(static_cast<unsigned>(
          _mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(key, v[k]))))));
    }
    out[rank] = keys[i];
  }
}

#include "metrics/model_index_scan_second.inc"

// The kernels the flat pass runs, inlined into it.
struct Avx2Ops {
  static constexpr auto move_leaf = &MoveLeafAvx2;
  static constexpr auto leaf_distances = &LeafDistancesAvx2;
  static constexpr auto select_leaves = &SelectLeavesAvx2;
  static constexpr auto scan_leaf = &ScanLeafAvx2;
  static constexpr auto sort_keys = &SortKeysAvx2;
  static constexpr auto filter = &FilterAvx2;
  static constexpr auto filter_second = &FilterSecondAvx2;
  static constexpr auto scatter_roots = &ScatterRootsAvx2;
  static constexpr auto scan_second = &ScanSecondAvx2;
  static constexpr auto camera_roots = &CameraRootsAvx2;
};

#include "metrics/model_index_flat_pass.inc"

}  // namespace

const Kernels& Avx2Kernels() {
  static constexpr Kernels kKernels{"avx2",
                                    &FlatPass<Avx2Ops>,
                                    &FilterAvx2,
                                    &ScanLeafAvx2,
                                    &MoveLeafAvx2,
                                    &PointErrorsAvx2,
                                    &ScatterRootsAvx2,
                                    &SortKeysAvx2,
                                    &FlatPassSecond<Avx2Ops>,
                                    &ScanSecondAvx2};
  return kKernels;
}

}  // namespace posebench::model_index_kernels
