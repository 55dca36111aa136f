// The AVX-512 kernels of the certified search (ScanSecondFn and FlatPassSecondFn's last step,
// metrics/model_index_kernels.h). Not a header: model_index_kernels_avx512.cc includes it inside
// its anonymous namespace, after its own helpers (TailMask).
// Plain C++ and intrinsics only.

// ScanSecondFn with eight queries a lane (the AVX2 version's operations,
// model_index_scan_second.inc; the tag put in with one ternary-logic operation).
[[gnu::always_inline]] inline double ScanSecondAvx512(
    const double* x0, const double* x1, const double* x2, const double* xx,
    const uint64_t* positions, uint32_t begin,
    uint32_t end, const double* c0, const double* c1, const double* c2, const uint32_t* active,
    uint32_t count, double* b1, double* b2, double* w, double wa, double wb, uint64_t tag) {
  const __m512i keep = _mm512_set1_epi64(static_cast<int64_t>(~tag));
  const __m512d inf = _mm512_set1_pd(__builtin_inf());
  const __m512d vwa = _mm512_set1_pd(wa), vwb = _mm512_set1_pd(wb);
  // (d & keep) | position: truth table 0xEA for (A & B) | C.
  const auto tagged = [&](__m512d d, __m512i position) {
    return _mm512_castsi512_pd(
        _mm512_ternarylogic_epi64(_mm512_castpd_si512(d), keep, position, 0xEA));
  };
  const uint32_t points = end - begin;
  const uint32_t rest = count & 7u;
  const bool rest_alone = rest * ((points + 7) / 8 + 4) < points;
  const uint32_t grouped = rest_alone ? count - rest : count;
  double largest = 0.0;
  __m512d largest_v = _mm512_setzero_pd();
  for (uint32_t i = 0; i < grouped; i += 8) {
    const __mmask8 tail = TailMask(i, grouped);
    const __m512d v0 = _mm512_maskz_loadu_pd(tail, c0 + i);
    const __m512d v1 = _mm512_maskz_loadu_pd(tail, c1 + i);
    const __m512d v2 = _mm512_maskz_loadu_pd(tail, c2 + i);
    // d = (|x|^2 + |c|^2) - 2 x.c: four operations a pair (header).
    const __m512d cc = _mm512_fmadd_pd(v2, v2, _mm512_fmadd_pd(v1, v1, _mm512_mul_pd(v0, v0)));
    const __m512d two = _mm512_set1_pd(-2.0);
    const __m512d m0 = _mm512_mul_pd(two, v0), m1 = _mm512_mul_pd(two, v1);
    const __m512d m2 = _mm512_mul_pd(two, v2);
    // The state in place (active = nullptr), else gathered by `active`.
    const __m256i where =
        active == nullptr ? _mm256_setzero_si256() : _mm256_maskz_loadu_epi32(tail, active + i);
    __m512d first = active == nullptr ? _mm512_mask_loadu_pd(inf, tail, b1 + i)
                                      : _mm512_mask_i32gather_pd(inf, tail, where, b1, 8);
    __m512d second = active == nullptr ? _mm512_mask_loadu_pd(inf, tail, b2 + i)
                                       : _mm512_mask_i32gather_pd(inf, tail, where, b2, 8);
    for (uint32_t j = begin; j < end; ++j) {
      const __m512d e = _mm512_fmadd_pd(
          _mm512_set1_pd(x0[j]), m0,
          _mm512_fmadd_pd(_mm512_set1_pd(x1[j]), m1,
                          _mm512_fmadd_pd(_mm512_set1_pd(x2[j]), m2,
                                          _mm512_add_pd(_mm512_set1_pd(xx[j]), cc))));
      const __m512d d = tagged(e, _mm512_set1_epi64(static_cast<int64_t>(positions[j])));
      second = _mm512_min_pd(second, _mm512_max_pd(first, d));
      first = _mm512_min_pd(first, d);
    }
    __m512d threshold = _mm512_fmadd_pd(vwa, first, vwb);
    if (active == nullptr) {
      if (w != nullptr) {
        threshold = _mm512_min_pd(_mm512_mask_loadu_pd(inf, tail, w + i), threshold);
        _mm512_mask_storeu_pd(w + i, tail, threshold);
      }
      _mm512_mask_storeu_pd(b1 + i, tail, first);
      _mm512_mask_storeu_pd(b2 + i, tail, second);
    } else {
      if (w != nullptr) {
        threshold = _mm512_min_pd(_mm512_mask_i32gather_pd(inf, tail, where, w, 8), threshold);
        _mm512_mask_i32scatter_pd(w, tail, where, threshold, 8);
      }
      _mm512_mask_i32scatter_pd(b1, tail, where, first, 8);
      _mm512_mask_i32scatter_pd(b2, tail, where, second, 8);
    }
    largest_v = _mm512_max_pd(largest_v, _mm512_maskz_mov_pd(tail, threshold));
  }
  if (grouped > 0) largest = _mm512_reduce_max_pd(largest_v);
  const uint32_t full_end = begin + (points & ~uint32_t{7});
  const __mmask8 last = TailMask(full_end, end);
  for (uint32_t i = grouped; i < count; ++i) {
    const __m512d v0 = _mm512_set1_pd(c0[i]), v1 = _mm512_set1_pd(c1[i]);
    const __m512d v2 = _mm512_set1_pd(c2[i]);
    const __m512d cc = _mm512_fmadd_pd(v2, v2, _mm512_fmadd_pd(v1, v1, _mm512_mul_pd(v0, v0)));
    const __m512d two = _mm512_set1_pd(-2.0);
    const __m512d m0 = _mm512_mul_pd(two, v0), m1 = _mm512_mul_pd(two, v1);
    const __m512d m2 = _mm512_mul_pd(two, v2);
    __m512d first = inf, second = inf;
    const auto step = [&](uint32_t j, __mmask8 valid) {
      const __m512d e = _mm512_fmadd_pd(
          _mm512_maskz_loadu_pd(valid, x0 + j), m0,
          _mm512_fmadd_pd(_mm512_maskz_loadu_pd(valid, x1 + j), m1,
                          _mm512_fmadd_pd(_mm512_maskz_loadu_pd(valid, x2 + j), m2,
                                          _mm512_add_pd(_mm512_maskz_loadu_pd(valid, xx + j), cc))));
      const __m512d d =
          _mm512_mask_mov_pd(inf, valid, tagged(e, _mm512_maskz_loadu_epi64(valid, positions + j)));
      second = _mm512_min_pd(second, _mm512_max_pd(first, d));
      first = _mm512_min_pd(first, d);
    };
    for (uint32_t j = begin; j < full_end; j += 8) step(j, static_cast<__mmask8>(0xFF));
    if (full_end < end) step(full_end, last);
    // The two smallest over the lanes: the smallest first, then the smallest of the seconds and
    // of the other firsts (the tagged values are distinct; +inf lanes may repeat), merged with
    // the query's (b1 <= b2).
    const double lane_first = _mm512_reduce_min_pd(first);
    const __mmask8 at = _mm512_cmp_pd_mask(first, _mm512_set1_pd(lane_first), _CMP_EQ_OQ);
    const double lane_second =
        _mm512_reduce_min_pd(_mm512_min_pd(second, _mm512_mask_mov_pd(first, at, inf)));
    const uint32_t a = active == nullptr ? i : active[i];
    const double f = b1[a] < lane_first ? b1[a] : lane_first;
    const double larger = b1[a] < lane_first ? lane_first : b1[a];
    double s = b2[a] < lane_second ? b2[a] : lane_second;
    s = larger < s ? larger : s;
    b1[a] = f;
    b2[a] = s;
    double threshold = wa * f + wb;
    if (w != nullptr) {
      threshold = threshold < w[a] ? threshold : w[a];
      w[a] = threshold;
    }
    largest = threshold > largest ? threshold : largest;
  }
  return largest;
}

// CameraRootsAvx2 (model_index_scan_second.inc) eight queries a lane: the same operations per
// lane, the certified lanes by mask, the roots scattered by `original`.
[[gnu::always_inline]] inline void CameraRootsAvx512(const double* x0, const double* x1,
                                                     const double* x2, uint32_t begin, uint32_t m,
                                                     const double* b1, const double* b2,
                                                     double wa, double wb, uint64_t tag,
                                                     const double cam[24], const uint32_t* original,
                                                     double* roots) {
  const auto moved = [&](const double* r, __m512d x, __m512d y, __m512d z, int row) {
    const __m512d a0 = _mm512_mul_pd(_mm512_set1_pd(r[3 * row]), x);
    const __m512d a1 = _mm512_mul_pd(_mm512_set1_pd(r[3 * row + 1]), y);
    const __m512d a2 = _mm512_mul_pd(_mm512_set1_pd(r[3 * row + 2]), z);
    const __m512d sum = row == 2 ? _mm512_add_pd(a0, _mm512_add_pd(a1, a2))
                                 : _mm512_add_pd(_mm512_add_pd(a0, a1), a2);
    return _mm512_add_pd(sum, _mm512_set1_pd(r[9 + row]));
  };
  const __m512i tag_v = _mm512_set1_epi64(static_cast<int64_t>(tag));
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  for (uint32_t k = 0; k < m; k += 8) {
    const __mmask8 tail = TailMask(k, m);
    const __m512d first = _mm512_maskz_loadu_pd(tail, b1 + k);
    const __mmask8 certified = _mm512_mask_cmp_pd_mask(
        tail, _mm512_maskz_loadu_pd(tail, b2 + k),
        _mm512_fmadd_pd(_mm512_set1_pd(wa), first, _mm512_set1_pd(wb)), _CMP_GE_OQ);
    // Uncertified lanes read their own point (any valid position).
    const __m512i own = _mm512_add_epi64(_mm512_set1_epi64(begin + k), lane);
    const __m512i j = _mm512_mask_and_epi64(own, certified, _mm512_castpd_si512(first), tag_v);
    const __m512d p0 = _mm512_maskz_loadu_pd(tail, x0 + begin + k);
    const __m512d p1 = _mm512_maskz_loadu_pd(tail, x1 + begin + k);
    const __m512d p2 = _mm512_maskz_loadu_pd(tail, x2 + begin + k);
    const __m512d zero = _mm512_setzero_pd();
    const __m512d q0 = _mm512_mask_i64gather_pd(zero, tail, j, x0, 8);
    const __m512d q1 = _mm512_mask_i64gather_pd(zero, tail, j, x1, 8);
    const __m512d q2 = _mm512_mask_i64gather_pd(zero, tail, j, x2, 8);
    const __m512d d0 = _mm512_sub_pd(moved(cam, p0, p1, p2, 0), moved(cam + 12, q0, q1, q2, 0));
    const __m512d d1 = _mm512_sub_pd(moved(cam, p0, p1, p2, 1), moved(cam + 12, q0, q1, q2, 1));
    const __m512d d2 = _mm512_sub_pd(moved(cam, p0, p1, p2, 2), moved(cam + 12, q0, q1, q2, 2));
    const __m512d root = _mm512_sqrt_pd(_mm512_add_pd(
        _mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)), _mm512_mul_pd(d2, d2)));
    const __m256i where = _mm256_maskz_loadu_epi32(tail, original + begin + k);
    _mm512_mask_i32scatter_pd(roots, tail, where,
                              _mm512_mask_mov_pd(_mm512_set1_pd(-1.0), certified, root), 8);
  }
}

