// ScanSecondFn (metrics/model_index_kernels.h) with AVX2 intrinsics, and the last step of
// FlatPassSecondFn. Not a header: model_index_kernels_avx2.cc includes it inside its anonymous
// namespace (the header says why nothing is shared between translation units). Plain C++ and
// intrinsics only.
//
// Per pair: d = d0 d0 + d1 d1 + d2 d2 with fused multiply-adds, tagged with the point's position
// (its low bits replaced), then b2 = min(b2, max(b1, d)) and b1 = min(b1, d): the two smallest
// of the tagged distances seen (all distinct). After the leaf, w = min(w, wa b1 + wb)
// (w = nullptr: no w kept; the thresholds are wa b1 + wb).

// The smallest of the four lanes (exact; never NaN here).
inline double SmallestOfFour(__m256d v) {
  const __m128d half = _mm_min_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_min_sd(half, _mm_unpackhi_pd(half, half)));
}

// kLow16: tag = 0xFFFF (model_index_tree.h), the position put in with one 16-bit blend instead of
// an and and an or (one vector operation a pair less; the same bits).
template <bool kLow16>
[[gnu::always_inline]] inline double ScanSecondTagged(
    const double* x0, const double* x1, const double* x2, const double* xx,
    const uint64_t* positions, uint32_t begin, uint32_t end, const double* c0, const double* c1,
    const double* c2, const uint32_t* active, uint32_t count, double* b1, double* b2, double* w,
    double wa, double wb, uint64_t tag) {
  // d = (|x|^2 + |c|^2) - 2 x.c: four operations a pair (model_index_kernels.h).
  const auto expanded = [](__m256d u0, __m256d u1, __m256d u2, __m256d* m0, __m256d* m1,
                           __m256d* m2) {
    const __m256d two = _mm256_set1_pd(-2.0);
    *m0 = _mm256_mul_pd(two, u0);
    *m1 = _mm256_mul_pd(two, u1);
    *m2 = _mm256_mul_pd(two, u2);
    return _mm256_fmadd_pd(u2, u2, _mm256_fmadd_pd(u1, u1, _mm256_mul_pd(u0, u0)));
  };
  const __m256d keep = _mm256_castsi256_pd(_mm256_set1_epi64x(static_cast<int64_t>(~tag)));
  // (d & ~tag) | position: positions are below tag + 1.
  const auto tagged_by = [&](__m256d d, __m256i position) {
    if constexpr (kLow16) {
      return _mm256_castsi256_pd(_mm256_blend_epi16(_mm256_castpd_si256(d), position, 0x11));
    } else {
      return _mm256_or_pd(_mm256_and_pd(d, keep), _mm256_castsi256_pd(position));
    }
  };
  const __m256d inf = _mm256_set1_pd(__builtin_inf());
  // Four queries a lane, every point broadcast against them; the last few (fewer than four)
  // either as one more such group or one at a time against four points a lane, whichever takes
  // fewer vector steps (as in ScanLeafAvx2).
  const uint32_t points = end - begin;
  const uint32_t rest = count & 3u;
  const bool rest_alone = rest * ((points + 3) / 4 + 4) < points;
  const uint32_t grouped = rest_alone ? count - rest : count;
  double largest = 0.0;
  // A group of four queries: its expanded coordinates and state. The queries are loaded as they
  // lie (the arrays are readable up to a multiple of 4 past count; lanes past it are never
  // stored), their state in place (active = nullptr) or gathered by `active` (lanes past the
  // count masked off).
  struct Group {
    __m256d m0, m1, m2, cc, first, second;
  };
  const auto start = [&](uint32_t i, uint32_t lanes) {
    Group g;
    g.cc = expanded(_mm256_loadu_pd(c0 + i), _mm256_loadu_pd(c1 + i), _mm256_loadu_pd(c2 + i),
                    &g.m0, &g.m1, &g.m2);
    if (active == nullptr) {
      g.first = _mm256_loadu_pd(b1 + i);
      g.second = _mm256_loadu_pd(b2 + i);
    } else {
      const __m128i where = _mm_loadu_si128(reinterpret_cast<const __m128i*>(active + i));
      const __m256d valid = _mm256_castsi256_pd(
          _mm256_cmpgt_epi64(_mm256_set1_epi64x(lanes), _mm256_setr_epi64x(0, 1, 2, 3)));
      g.first = _mm256_mask_i32gather_pd(inf, b1, where, valid, 8);
      g.second = _mm256_mask_i32gather_pd(inf, b2, where, valid, 8);
    }
    return g;
  };
  const auto pair = [&](Group& g, __m256d p0, __m256d p1, __m256d p2, __m256d pp,
                        __m256i position) {
    const __m256d d = _mm256_fmadd_pd(
        p0, g.m0, _mm256_fmadd_pd(p1, g.m1, _mm256_fmadd_pd(p2, g.m2, _mm256_add_pd(pp, g.cc))));
    const __m256d tagged = tagged_by(d, position);
    g.second = _mm256_min_pd(g.second, _mm256_max_pd(g.first, tagged));
    g.first = _mm256_min_pd(g.first, tagged);
  };
  const auto finish = [&](const Group& g, uint32_t i, uint32_t lanes) {
    alignas(32) double gb1[4], gb2[4], gw[4];
    _mm256_store_pd(gb1, g.first);
    _mm256_store_pd(gb2, g.second);
    _mm256_store_pd(gw, _mm256_fmadd_pd(_mm256_set1_pd(wa), g.first, _mm256_set1_pd(wb)));
    for (uint32_t l = 0; l < lanes; ++l) {
      const uint32_t a = active == nullptr ? i + l : active[i + l];
      b1[a] = gb1[l];
      b2[a] = gb2[l];
      double threshold = gw[l];
      if (w != nullptr) {
        threshold = threshold < w[a] ? threshold : w[a];
        w[a] = threshold;
      }
      largest = threshold > largest ? threshold : largest;
    }
  };
  // Eight queries at a time, two groups sharing each point's broadcasts (the scan is bound by
  // its loads: five a point), then four.
  uint32_t k = 0;
  for (; k + 8 <= grouped; k += 8) {
    Group g = start(k, 4), h = start(k + 4, 4);
    for (uint32_t j = begin; j < end; ++j) {
      const __m256d p0 = _mm256_broadcast_sd(x0 + j), p1 = _mm256_broadcast_sd(x1 + j);
      const __m256d p2 = _mm256_broadcast_sd(x2 + j), pp = _mm256_broadcast_sd(xx + j);
      const __m256i position = _mm256_set1_epi64x(static_cast<int64_t>(positions[j]));
      pair(g, p0, p1, p2, pp, position);
      pair(h, p0, p1, p2, pp, position);
    }
    finish(g, k, 4);
    finish(h, k + 4, 4);
  }
  for (; k < grouped; k += 4) {
    const uint32_t lanes = grouped - k < 4 ? grouped - k : 4;
    Group g = start(k, lanes);
    for (uint32_t j = begin; j < end; ++j) {
      pair(g, _mm256_broadcast_sd(x0 + j), _mm256_broadcast_sd(x1 + j), _mm256_broadcast_sd(x2 + j),
           _mm256_broadcast_sd(xx + j), _mm256_set1_epi64x(static_cast<int64_t>(positions[j])));
    }
    finish(g, k, lanes);
  }
  const uint32_t full_end = begin + (points & ~uint32_t{3});
  const __m256d past = _mm256_castsi256_pd(_mm256_cmpgt_epi64(
      _mm256_setr_epi64x(1, 2, 3, 4), _mm256_set1_epi64x(static_cast<int64_t>(end - full_end))));
  for (uint32_t i = grouped; i < count; ++i) {
    const __m256d v0 = _mm256_set1_pd(c0[i]), v1 = _mm256_set1_pd(c1[i]);
    const __m256d v2 = _mm256_set1_pd(c2[i]);
    __m256d m0, m1, m2;
    const __m256d cc = expanded(v0, v1, v2, &m0, &m1, &m2);
    __m256d first = inf, second = inf;
    const auto step = [&](uint32_t j, __m256d invalid) {
      const __m256d d = _mm256_fmadd_pd(
          _mm256_loadu_pd(x0 + j), m0,
          _mm256_fmadd_pd(_mm256_loadu_pd(x1 + j), m1,
                          _mm256_fmadd_pd(_mm256_loadu_pd(x2 + j), m2,
                                          _mm256_add_pd(_mm256_loadu_pd(xx + j), cc))));
      __m256d tagged =
          tagged_by(d, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(positions + j)));
      tagged = _mm256_blendv_pd(tagged, inf, invalid);
      second = _mm256_min_pd(second, _mm256_max_pd(first, tagged));
      first = _mm256_min_pd(first, tagged);
    };
    for (uint32_t j = begin; j < full_end; j += 4) step(j, _mm256_setzero_pd());
    if (full_end < end) step(full_end, past);
    // The two smallest over the lanes: the smallest first, then the smallest of the seconds and
    // of the other firsts (the tagged values are distinct; +inf lanes may repeat), merged with
    // the query's (b1 <= b2).
    const double lane_first = SmallestOfFour(first);
    const __m256d at = _mm256_cmp_pd(first, _mm256_set1_pd(lane_first), _CMP_EQ_OQ);
    const double lane_second =
        SmallestOfFour(_mm256_min_pd(second, _mm256_blendv_pd(first, inf, at)));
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

[[gnu::always_inline]] inline double ScanSecondAvx2(
    const double* x0, const double* x1, const double* x2, const double* xx,
    const uint64_t* positions, uint32_t begin, uint32_t end, const double* c0, const double* c1,
    const double* c2, const uint32_t* active, uint32_t count, double* b1, double* b2, double* w,
    double wa, double wb, uint64_t tag) {
  return tag == 0xFFFF ? ScanSecondTagged<true>(x0, x1, x2, xx, positions, begin, end, c0, c1, c2,
                                                active, count, b1, b2, w, wa, wb, tag)
                       : ScanSecondTagged<false>(x0, x1, x2, xx, positions, begin, end, c0, c1, c2,
                                                 active, count, b1, b2, w, wa, wb, tag);
}

// The certified queries' camera-frame distances (FlatPassSecondFn's last step), four a lane: for
// k < m, where b2[k] >= W(b1[k]) = wa b1[k] + wb (FlatPassSecond's thresholds), with p = x[begin +
// k] and q = x[j], j = the position in b1[k]'s tag,
//   roots[original[begin + k]] = sqrt((d0 d0 + d1 d1) + d2 d2), d = (G p) - (E q),
// G p and E q in the operations of Eigen's Matrix3d * Vector3d + Vector3d in this build (rows 0
// and 1 left to right, row 2 as a0 + (a1 + a2), then + t; as PointErrorsFn), no fused
// multiply-add: the bits of MeanNearestDistanceCameraBruteForce's per-point minimum. Elsewhere
// roots[...] = -1. cam = G then E, each row-major R then t.
[[gnu::always_inline]] inline void CameraRootsAvx2(const double* x0, const double* x1,
                                                   const double* x2, uint32_t begin, uint32_t m,
                                                   const double* b1, const double* b2, double wa,
                                                   double wb, uint64_t tag, const double cam[24],
                                                   const uint32_t* original, double* roots) {
  const auto moved = [&](const double* r, __m256d x, __m256d y, __m256d z, int row) {
    const __m256d a0 = _mm256_mul_pd(_mm256_set1_pd(r[3 * row]), x);
    const __m256d a1 = _mm256_mul_pd(_mm256_set1_pd(r[3 * row + 1]), y);
    const __m256d a2 = _mm256_mul_pd(_mm256_set1_pd(r[3 * row + 2]), z);
    const __m256d sum = row == 2 ? _mm256_add_pd(a0, _mm256_add_pd(a1, a2))
                                 : _mm256_add_pd(_mm256_add_pd(a0, a1), a2);
    return _mm256_add_pd(sum, _mm256_set1_pd(r[9 + row]));
  };
  const __m256i tag_v = _mm256_set1_epi64x(static_cast<int64_t>(tag));
  for (uint32_t k = 0; k < m; k += 4) {
    const uint32_t lanes = m - k < 4 ? m - k : 4;
    // Lanes past m and uncertified ones read their own point (x is readable up to 3 past the
    // last leaf); b1, b2, w are readable up to m rounded up to 4.
    const __m256d first = _mm256_loadu_pd(b1 + k);
    const __m256d certified =
        _mm256_cmp_pd(_mm256_loadu_pd(b2 + k),
                      _mm256_fmadd_pd(_mm256_set1_pd(wa), first, _mm256_set1_pd(wb)), _CMP_GE_OQ);
    const __m256i own = _mm256_add_epi64(_mm256_set1_epi64x(static_cast<int64_t>(begin + k)),
                                         _mm256_setr_epi64x(0, 1, 2, 3));
    const __m256i named = _mm256_and_si256(_mm256_castpd_si256(first), tag_v);
    const __m256i j = _mm256_castpd_si256(
        _mm256_blendv_pd(_mm256_castsi256_pd(own), _mm256_castsi256_pd(named), certified));
    const __m256d p0 = _mm256_loadu_pd(x0 + begin + k), p1 = _mm256_loadu_pd(x1 + begin + k);
    const __m256d p2 = _mm256_loadu_pd(x2 + begin + k);
    const __m256d q0 = _mm256_i64gather_pd(x0, j, 8), q1 = _mm256_i64gather_pd(x1, j, 8);
    const __m256d q2 = _mm256_i64gather_pd(x2, j, 8);
    const __m256d d0 = _mm256_sub_pd(moved(cam, p0, p1, p2, 0), moved(cam + 12, q0, q1, q2, 0));
    const __m256d d1 = _mm256_sub_pd(moved(cam, p0, p1, p2, 1), moved(cam + 12, q0, q1, q2, 1));
    const __m256d d2 = _mm256_sub_pd(moved(cam, p0, p1, p2, 2), moved(cam + 12, q0, q1, q2, 2));
    const __m256d root = _mm256_sqrt_pd(_mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1)), _mm256_mul_pd(d2, d2)));
    alignas(32) double out[4];
    _mm256_store_pd(out, _mm256_blendv_pd(_mm256_set1_pd(-1.0), root, certified));
    for (uint32_t l = 0; l < lanes; ++l) roots[original[begin + k + l]] = out[l];
  }
}
