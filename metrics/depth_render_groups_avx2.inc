// Included by metrics/depth_render_kernels_avx2.cc only, inside its anonymous namespace after
// the per-triangle paths (DrawWhole): the groups of the AVX2 face loop, triangles at most eight
// samples wide and eight rows tall drawn four at a time, one per lane, out of the faces' order.
// Compiled with the AVX2 translation unit's flags (intrinsics, GCC's generic vectors and plain
// C++ only).

// Triangles at most eight samples wide and eight rows tall, in groups of four of one size (one
// triangle per lane), out of the faces' order: each waits, by index, in the buffer of its size
// (64 faces; TakeFour takes a face loop's four without a branch per face), and a size is drawn,
// group after group, when its buffer is full (DrawSize) and at the end (Finish).
//
// Why the order cannot matter: the depth test keeps, at each pixel, the smallest depth drawn
// there (an empty pixel, 0, takes any), which does not depend on the order in which the depths
// come, as long as no depth drawn is 0 or NaN (a 0 would empty the pixel again, a NaN would stick
// or be skipped by order). The bounds are the samples inside, in any order. The constructor
// takes the triangles only when every vertex a face can use (1/z > 0) has |u|, |v| <= 1e8 and a
// finite 1/z within a factor 1e6 of every other, and |depth_scale| is finite and not tiny: then
// |area| >= 1e-12 keeps every weight finite, an inside sample's weights are in [-1e-9, 1 + 1e-8]
// (they sum to 1), so its denominator is at least a quarter of the smallest 1/z, and its depth is
// finite and far from 0. Otherwise every face is drawn in order, as the portable version draws it.
// With |depth_scale| <= 1e37 times the smallest 1/z also required, every depth is finite (at most
// 4e37), so while the faces are drawn an empty pixel is +inf (the pixels the vertices' extent can
// reach, 0 to +inf before, +inf to 0 after; on only when none of them holds -0 or +inf already),
// and a lane's depth test is a minimum (+inf where the sample is outside; a NaN pixel keeps its
// NaN), the same as "take it where the pixel is 0 or farther".
//
// Each sample gets the operations of the portable version: its row's weights at the row's first
// sample ((a + e y) + b x_lo for a narrow triangle, at most four samples wide; from RowSpan's span
// for a wide one), then stepped in sequence, w2 = (1 - w0) - w1, the denominator and one
// division, so a pixel receives the same depths as in order and keeps the same smallest one.
class Deferred {
 public:
  Deferred(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
           double depth_scale, float* depth, int width, int height, bool all_zero)
      : verts_(verts), faces_(faces), depth_(depth), width_(width), scale_(depth_scale) {
    for (int c = 0; c <= kClasses; ++c) n_[c] = 0;
    // Over the vertices a face can use (1/z > 0): all |u|, |v| <= 1e8 (false for NaN) and 1/z
    // finite, and the smallest and largest 1/z; four vertices at a time (u, v, 1/z by a 4 x 4
    // transpose of their first 32 bytes).
    const __m256d limit = _mm256_set1_pd(1e8), inf = _mm256_set1_pd(kInf),
                  zero = _mm256_setzero_pd();
    const __m256d sign = _mm256_set1_pd(-0.0);
    __m256d bad = zero, lo = inf, hi = zero;
    __m256d u_lo = inf, u_hi = _mm256_set1_pd(-kInf), v_lo = inf, v_hi = u_hi;
    int i = 0;
    for (; i + 4 <= n_vertices; i += 4) {
      const double* q = reinterpret_cast<const double*>(verts + i);
      const __m256d r0 = _mm256_loadu_pd(q), r1 = _mm256_loadu_pd(q + 5);
      const __m256d r2 = _mm256_loadu_pd(q + 10), r3 = _mm256_loadu_pd(q + 15);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      const __m256d u = _mm256_permute2f128_pd(t0, t2, 0x20),
                    v = _mm256_permute2f128_pd(t1, t3, 0x20);
      const __m256d iz = _mm256_permute2f128_pd(t0, t2, 0x31);
      const __m256d used = _mm256_cmp_pd(iz, zero, _CMP_GT_OQ);
      const __m256d ok =
          _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign, u), limit, _CMP_LE_OQ),
                                      _mm256_cmp_pd(_mm256_andnot_pd(sign, v), limit, _CMP_LE_OQ)),
                        _mm256_cmp_pd(iz, inf, _CMP_LT_OQ));
      bad = _mm256_or_pd(bad, _mm256_andnot_pd(ok, used));
      lo = _mm256_min_pd(lo, _mm256_blendv_pd(inf, iz, used));
      hi = _mm256_max_pd(hi, _mm256_blendv_pd(zero, iz, used));
      u_lo = _mm256_min_pd(u_lo, _mm256_blendv_pd(inf, u, used));
      u_hi = _mm256_max_pd(u_hi, _mm256_blendv_pd(-inf, u, used));
      v_lo = _mm256_min_pd(v_lo, _mm256_blendv_pd(inf, v, used));
      v_hi = _mm256_max_pd(v_hi, _mm256_blendv_pd(-inf, v, used));
    }
    alignas(32) double los[4], his[4], ext[4][4];
    _mm256_store_pd(los, lo);
    _mm256_store_pd(his, hi);
    _mm256_store_pd(ext[0], u_lo);
    _mm256_store_pd(ext[1], u_hi);
    _mm256_store_pd(ext[2], v_lo);
    _mm256_store_pd(ext[3], v_hi);
    double box[4] = {kInf, -kInf, kInf, -kInf};  // the smallest and largest u, then v, of them
    for (int l = 0; l < 4; ++l) {
      box[0] = MinDouble(box[0], ext[0][l]), box[1] = MaxDouble(box[1], ext[1][l]);
      box[2] = MinDouble(box[2], ext[2][l]), box[3] = MaxDouble(box[3], ext[3][l]);
    }
    bool finite = _mm256_movemask_pd(bad) == 0;
    double iz_lo = MinDouble(MinDouble(los[0], los[1]), MinDouble(los[2], los[3]));
    double iz_hi = MaxDouble(MaxDouble(his[0], his[1]), MaxDouble(his[2], his[3]));
    for (; i < n_vertices; ++i) {
      const ProjectedVertex& q = verts[i];
      if (!(q.iz > 0)) continue;  // no face draws with it
      finite = finite & (__builtin_fabs(q.u) <= 1e8) & (__builtin_fabs(q.v) <= 1e8) & (q.iz < kInf);
      iz_lo = q.iz < iz_lo ? q.iz : iz_lo;
      iz_hi = q.iz > iz_hi ? q.iz : iz_hi;
      box[0] = MinDouble(box[0], q.u), box[1] = MaxDouble(box[1], q.u);
      box[2] = MinDouble(box[2], q.v), box[3] = MaxDouble(box[3], q.v);
    }
    const double abs_scale = __builtin_fabs(depth_scale);
    on_ = finite && iz_hi <= 1e6 * iz_lo && abs_scale <= 1e37 * iz_lo &&
          (iz_hi == 0.0 || abs_scale >= 1e-30 * iz_hi) && n_vertices < (1 << 28) &&
          n_faces < (size_t{1} << 31);
    if (!on_ || !(box[0] <= box[1]) || !(box[2] <= box[3])) return;
    // The pixels any face can write: the samples within the used vertices' extent, in the image.
    rect_[0] = MaxInt(0, static_cast<int>(__builtin_ceil(box[0])));
    rect_[1] = MaxInt(0, static_cast<int>(__builtin_ceil(box[2])));
    rect_[2] = MinInt(width - 1, static_cast<int>(__builtin_floor(box[1])));
    rect_[3] = MinInt(height - 1, static_cast<int>(__builtin_floor(box[3])));
    // An empty pixel is +inf while the faces are drawn (the depth test is then a minimum): the
    // image there must hold no -0 (empty, but ordered below a depth) and no +inf (it would come
    // back empty). A cleared image holds +0 only: filled, not read.
    if (all_zero) {
      Fill(kInfBits);
      return;
    }
    if (ForRect([](__m256i bits) {
          return _mm256_or_si256(_mm256_cmpeq_epi32(bits, _mm256_set1_epi32(kMinusZeroBits)),
                                 _mm256_cmpeq_epi32(bits, _mm256_set1_epi32(kInfBits)));
        })) {
      on_ = false;
      return;
    }
    Swap(0, kInfBits);
  }

  // Whether the faces can be drawn out of order.
  bool on() const { return on_; }

  // Takes face `face`, set up as t, when at most eight samples wide and eight rows tall, into the
  // buffer of its size.
  bool Take(const Triangle& t, size_t face) {
    const int nx = t.x_hi - t.x_lo, ny = t.y_hi - t.y_lo;  // columns and rows, minus one
    if (!on_ || ny > 7 || nx > 7) return false;
    const int c = 8 * nx + ny;
    const int n = n_[c];
    faces_of_[c][n] = static_cast<int>(face);
    n_[c] = n + 1;
    if (n + 1 > kCapacity - 4) DrawSize(c);
    return true;
  }

  // Faces face .. face + 3 into the buffers of their sizes, size[l] for face + l: 8 (columns - 1)
  // + rows - 1 for a triangle at most eight samples wide and eight rows tall, kClasses for one not
  // taken (a scratch buffer, emptied again). Only its index is kept: its weights are computed when
  // its size is drawn. No branch per face (whether a lane's face is taken, and of which size, is
  // unpredictable): a size is drawn when its buffer has no room left for four more (DrawSize),
  // so each size's drawing function and row count repeat call after call, and the faces' indices
  // were stored long before they are read.
  void TakeFour(const int size[4], int face) {
    bool full = false;
    for (int l = 0; l < 4; ++l) {
      const int c = size[l];
      const int n = n_[c];
      faces_of_[c][n] = face + l;
      n_[c] = n + 1;
      full |= n + 1 > kCapacity - 4;
    }
    n_[kClasses] = 0;
    if (full) {
      for (int l = 0; l < 4; ++l) {
        if (n_[size[l]] > kCapacity - 4) DrawSize(size[l]);
      }
    }
  }

  void Finish(int bounds[4]) {
    FinishGroups(bounds);
    if (on_) Swap(kInfBits, 0);
  }

 private:
  static constexpr int kInfBits = 0x7f800000, kMinusZeroBits = static_cast<int>(0x80000000u);

  // Whether `test` (8 pixels' bits to a mask of 32-bit lanes) holds for a pixel of rect_.
  template <typename Test>
  bool ForRect(Test test) const {
    __m256i any = _mm256_setzero_si256();
    for (int y = rect_[1]; y <= rect_[3]; ++y) {
      const float* row = depth_ + static_cast<size_t>(y) * static_cast<size_t>(width_);
      int x = rect_[0];
      for (; x + 8 <= rect_[2] + 1; x += 8) {
        any = _mm256_or_si256(any,
                              test(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + x))));
      }
      for (; x <= rect_[2]; ++x) {
        any = _mm256_or_si256(any, test(_mm256_set1_epi32(__builtin_bit_cast(int, row[x]))));
      }
    }
    return _mm256_movemask_epi8(any) != 0;
  }

  // Every pixel of rect_ set to the bits `to`.
  void Fill(int to) {
    const __m256i t = _mm256_set1_epi32(to);
    for (int y = rect_[1]; y <= rect_[3]; ++y) {
      float* row = depth_ + static_cast<size_t>(y) * static_cast<size_t>(width_);
      int x = rect_[0];
      for (; x + 8 <= rect_[2] + 1; x += 8) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + x), t);
      }
      for (; x <= rect_[2]; ++x) row[x] = __builtin_bit_cast(float, to);
    }
  }

  // The pixels of rect_ whose bits are `from` set to `to`.
  void Swap(int from, int to) {
    const __m256i f = _mm256_set1_epi32(from), t = _mm256_set1_epi32(to);
    for (int y = rect_[1]; y <= rect_[3]; ++y) {
      float* row = depth_ + static_cast<size_t>(y) * static_cast<size_t>(width_);
      int x = rect_[0];
      for (; x + 8 <= rect_[2] + 1; x += 8) {
        __m256i* at = reinterpret_cast<__m256i*>(row + x);
        const __m256i bits = _mm256_loadu_si256(at);
        _mm256_storeu_si256(at, _mm256_blendv_epi8(bits, t, _mm256_cmpeq_epi32(bits, f)));
      }
      for (; x <= rect_[2]; ++x) {
        if (__builtin_bit_cast(int, row[x]) == from) row[x] = __builtin_bit_cast(float, to);
      }
    }
  }

  // Draws the faces of size c in groups of four; the one to three left over (the buffer's end
  // without a group) go back to its start.
  void DrawSize(int c) {
    const DrawGroupFn draw = kDrawGroup[c / 8];
    const int n = n_[c], groups = n / 4;
    int* f = faces_of_[c];
    // Each group set up one ahead of its drawing (its loads of faces and vertices, which can
    // miss the first-level cache, overlap the group before it).
    Lanes4 w[2];
    if (groups > 0) w[0] = SetUp(f);
    for (int g = 0; g < groups; ++g) {
      if (g + 1 < groups) w[(g + 1) & 1] = SetUp(f + 4 * (g + 1));
      draw(w[g & 1], V4l{-1, -1, -1, -1}, c % 8 + 1, scale_, depth_, width_, written_);
    }
    for (int l = 0; l < n - 4 * groups; ++l) f[l] = f[4 * groups + l];
    n_[c] = n - 4 * groups;
  }

  void FinishGroups(int bounds[4]) {
    for (int c = 0; c < kClasses; ++c) {
      if (n_[c] == 0) continue;
      DrawSize(c);
      const int n = n_[c];
      if (n == 0) continue;
      // The missing lanes repeat lane 0, masked: they store back what they read.
      int* f = faces_of_[c];
      const V4l valid = {-1, n > 1 ? -1 : 0, n > 2 ? -1 : 0, n > 3 ? -1 : 0};
      for (int l = n; l < 4; ++l) f[l] = f[0];
      kDrawGroup[c / 8](SetUp(f), valid, c % 8 + 1, scale_, depth_, width_, written_);
      n_[c] = 0;
    }
    if (written_[2] < written_[0]) return;
    if (bounds[2] < bounds[0]) {
      for (int k = 0; k < 4; ++k) bounds[k] = written_[k];
    } else {
      bounds[0] = MinInt(bounds[0], written_[0]);
      bounds[1] = MinInt(bounds[1], written_[1]);
      bounds[2] = MaxInt(bounds[2], written_[2]);
      bounds[3] = MaxInt(bounds[3], written_[3]);
    }
    written_[0] = written_[1] = 1 << 30;
    written_[2] = written_[3] = -1;
  }

 public:
  // Four faces (f: their indices) set up as SetUpFour sets them up (the same vertices, the same
  // operations).
  Lanes4 SetUp(const int* face) const {
    const int* const f[4] = {
        faces_ + 3 * static_cast<size_t>(face[0]), faces_ + 3 * static_cast<size_t>(face[1]),
        faces_ + 3 * static_cast<size_t>(face[2]), faces_ + 3 * static_cast<size_t>(face[3])};
    const Four q = LoadFour(verts_, f);
    Lanes4 w;
    Weights(q, Area(q), &w);
    w.x = __builtin_convertvector(FirstColumn(q), V4i);
    w.y = __builtin_convertvector(FirstRow(q), V4i);
    return w;
  }
  static constexpr int kClasses = 64;  // the sizes: 8 (columns - 1) + rows - 1

 private:
  // Draws a group of NX columns and `rows` rows (valid: its lanes that hold a triangle).
  using DrawGroupFn = void (*)(const Lanes4& g, V4l valid, int rows, double depth_scale,
                               float* depth, int width, int written[4]);
  template <int NX>
  static void DrawGroup(const Lanes4& g, V4l valid, int rows, double depth_scale, float* depth,
                        int width, int written[4]);
  template <int NX>
  static void DrawWideGroup(const Lanes4& g, V4l valid, int rows, double depth_scale, float* depth,
                            int width, int written[4]);
  static const DrawGroupFn kDrawGroup[8];  // by columns - 1

  const ProjectedVertex* verts_;
  const int* faces_;
  float* depth_;
  int width_;
  double scale_;
  bool on_ = false;
  int rect_[4] = {0, 0, -1, -1};  // x1, y1, x2, y2: the pixels empty as +inf while on_
  int written_[4] = {1 << 30, 1 << 30, -1, -1};
  // The faces taken, by size (the last row: a scratch for the lanes not taken), and how many.
  static constexpr int kCapacity = 64;
  int faces_of_[kClasses + 1][kCapacity];
  int n_[kClasses + 1];
};

// The depth test of one pixel at `at` with lane L of the samples' depths z (+inf where outside):
// the smaller of the two, the pixel's where it is NaN (an empty pixel is +inf here).
template <int L>
inline void LaneTest(float* at, __m128 z) {
  const __m128 zl = L == 0 ? z : _mm_shuffle_ps(z, z, L);
  _mm_store_ss(at, _mm_min_ss(zl, _mm_load_ss(at)));
}

// Widens written = {x1, y1, x2, y2} by the pixels x1 .. x2, y1 .. y2 where `any` (selects, not
// branches: whether a lane's triangle held a sample is unpredictable).
inline void WidenBy(int written[4], bool any, int x1, int y1, int x2, int y2) {
  written[0] = MinInt(written[0], any ? x1 : 1 << 30);
  written[1] = MinInt(written[1], any ? y1 : 1 << 30);
  written[2] = MaxInt(written[2], any ? x2 : -1);
  written[3] = MaxInt(written[3], any ? y2 : -1);
}

// The samples of four triangles of NX columns and rows_n rows, lane l one triangle; each sample's
// depth test done lane after lane (two triangles can share a pixel).
template <int NX>
void Deferred::DrawGroup(const Lanes4& g, V4l valid, int rows_n, double depth_scale, float* depth,
                         int width, int written[4]) {
  const V4d eps = Splat(kEps), one = Splat(1.0), scale = Splat(depth_scale);
  const V4d b0 = g.b0, b1 = g.b1, iz0 = g.iz0, iz1 = g.iz1, iz2 = g.iz2;
  const V4d x = {static_cast<double>(g.x[0]), static_cast<double>(g.x[1]),
                 static_cast<double>(g.x[2]), static_cast<double>(g.x[3])};
  const V4d y0 = {static_cast<double>(g.y[0]), static_cast<double>(g.y[1]),
                  static_cast<double>(g.y[2]), static_cast<double>(g.y[3])};
  const V4d start0 = b0 * x, start1 = b1 * x;
  float* at[4];
  for (int l = 0; l < 4; ++l) {
    at[l] = depth + static_cast<size_t>(g.y[l]) * static_cast<size_t>(width) +
            static_cast<size_t>(g.x[l]);
  }
  // Intrinsics (a generic vector's `m ? a : b` compares m with 0 again): `out` is all ones where
  // a sample is outside (a weight below kEps, or a lane without a triangle), the complement of
  // DrawNarrow's `inside`.
  const __m256d invalid = _mm256_castsi256_pd(~(__m256i)valid);
  const __m256d inf = _mm256_set1_pd(kInf);
  // Lane by lane, bit r / k: a sample inside in row r / column k.
  __m256d rows = _mm256_setzero_pd(), cols = _mm256_setzero_pd();
  for (int r = 0; r < rows_n; ++r) {
    const V4d y = y0 + Splat(r);
    V4d w0 = (g.a0 + g.e0 * y) + start0;
    V4d w1 = (g.a1 + g.e1 * y) + start1;
    __m256d row_out = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    for (int k = 0; k < NX; ++k) {
      const V4d w2 = (one - w0) - w1;
      const __m256d out =
          _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd((__m256d)w0, (__m256d)eps, _CMP_LT_OQ),
                                    _mm256_cmp_pd((__m256d)w1, (__m256d)eps, _CMP_LT_OQ)),
                       _mm256_or_pd(_mm256_cmp_pd((__m256d)w2, (__m256d)eps, _CMP_LT_OQ), invalid));
      const V4d denom = (w0 * iz0 + w1 * iz1) + w2 * iz2;
      // +inf where outside (as a double, then rounded: +inf).
      const __m256d q =
          _mm256_div_pd((__m256d)scale, _mm256_blendv_pd((__m256d)denom, (__m256d)one, out));
      const __m128 z = _mm256_cvtpd_ps(_mm256_blendv_pd(q, inf, out));
      const size_t off = static_cast<size_t>(r) * static_cast<size_t>(width) + k;
      LaneTest<0>(at[0] + off, z);
      LaneTest<1>(at[1] + off, z);
      LaneTest<2>(at[2] + off, z);
      LaneTest<3>(at[3] + off, z);
      row_out = _mm256_and_pd(row_out, out);
      cols = _mm256_or_pd(cols,
                          _mm256_andnot_pd(out, _mm256_castsi256_pd(_mm256_set1_epi64x(1ll << k))));
      w0 += b0;
      w1 += b1;
    }
    rows = _mm256_or_pd(
        rows, _mm256_andnot_pd(row_out, _mm256_castsi256_pd(_mm256_set1_epi64x(1ll << r))));
  }
  alignas(32) long long rows_l[4], cols_l[4];
  _mm256_store_pd(reinterpret_cast<double*>(rows_l), rows);
  _mm256_store_pd(reinterpret_cast<double*>(cols_l), cols);
  for (int l = 0; l < 4; ++l) {
    const auto rl = static_cast<unsigned>(rows_l[l]), cl = static_cast<unsigned>(cols_l[l]);
    const int x1 = g.x[l] + __builtin_ctz(cl | 16u), x2 = g.x[l] + 31 - __builtin_clz(cl | 1u);
    const int y1 = g.y[l] + __builtin_ctz(rl | 256u), y2 = g.y[l] + 31 - __builtin_clz(rl | 1u);
    WidenBy(written, rl != 0, x1, y1, x2, y2);
  }
}

// The samples of four wide triangles (spans) of NX columns (5 to 8) and rows_n rows, lane l one
// triangle: each row's span as RowSpan computes it, lane by lane (its first sample, weights and
// last sample), then the span's samples stepped as SampleRow steps them, masked past its end.
template <int NX>
void Deferred::DrawWideGroup(const Lanes4& g, V4l valid, int rows_n, double depth_scale,
                             float* depth, int width, int written[4]) {
  const V4d eps = Splat(kEps), one = Splat(1.0), scale = Splat(depth_scale), zero = Splat(0.0);
  const __m128 inf = _mm_set1_ps(__builtin_inff());
  const V4d b0 = g.b0, b1 = g.b1, iz0 = g.iz0, iz1 = g.iz1, iz2 = g.iz2;
  const V4d slope[3] = {b0, b1, -b0 - b1};
  V4d inv[3];
  for (int k = 0; k < 3; ++k) inv[k] = slope[k] != zero ? one / slope[k] : zero;
  const V4d x_lo = {static_cast<double>(g.x[0]), static_cast<double>(g.x[1]),
                    static_cast<double>(g.x[2]), static_cast<double>(g.x[3])};
  const V4d x_hi = x_lo + Splat(NX - 1);
  const V4d y0 = {static_cast<double>(g.y[0]), static_cast<double>(g.y[1]),
                  static_cast<double>(g.y[2]), static_cast<double>(g.y[3])};
  const V4i x_lo_i = {g.x[0], g.x[1], g.x[2], g.x[3]};
  const V4i x_hi_i = x_lo_i + (NX - 1);
  float* row0[4];
  for (int l = 0; l < 4; ++l)
    row0[l] = depth + static_cast<size_t>(g.y[l]) * static_cast<size_t>(width);
  V4i rows = {0, 0, 0, 0};                    // lane by lane, bit r: a sample inside in row r
  V4i first = x_hi_i + 1, last = x_lo_i - 1;  // lane by lane, the samples inside
  for (int r = 0; r < rows_n; ++r) {
    const V4d y = y0 + Splat(r);
    // RowSpan, lane by lane.
    const V4d c0w = g.a0 + g.e0 * y, c1w = g.a1 + g.e1 * y;
    const V4d cs[3] = {c0w, c1w, (one - c0w) - c1w};
    V4d lo = x_lo, hi = x_hi;
    for (int k = 0; k < 3; ++k) {
      const V4d at = (eps - cs[k]) * inv[k];
      const V4l pos = slope[k] > zero, neg = slope[k] < zero;
      lo = pos ? (lo < at ? at : lo) : lo;
      hi = neg ? (at < hi ? at : hi) : hi;
      hi = (~pos & ~neg & (cs[k] < eps)) ? Splat(-kInf) : hi;  // RowSpan's "no sample"
    }
    const V4l row_ok = ~(hi < lo - Splat(2.0)) & valid;
    const auto floor4 = [](V4d a) { return (V4d)_mm256_floor_pd((__m256d)a); };
    const auto ceil4 = [](V4d a) { return (V4d)_mm256_ceil_pd((__m256d)a); };
    V4d xa = floor4(lo) - one, xb = ceil4(hi) + one;
    xa = row_ok ? (xa < x_lo ? x_lo : xa) : x_lo;
    xb = row_ok ? (x_hi < xb ? x_hi : xb) : x_lo - one;
    V4d w0 = c0w + b0 * xa, w1 = c1w + b1 * xa;
    const V4i xa_i = __builtin_convertvector(xa, V4i), xb_i = __builtin_convertvector(xb, V4i);
    const size_t off = static_cast<size_t>(r) * static_cast<size_t>(width);
    for (int k = 0; k < NX; ++k) {
      const V4i x = xa_i + k;
      const V4d w2 = (one - w0) - w1;
      const V4l in_span = __builtin_convertvector(x <= xb_i, V4l);
      const V4l inside = ~(w0 < eps) & ~(w1 < eps) & ~(w2 < eps) & in_span;
      const V4d denom = (w0 * iz0 + w1 * iz1) + w2 * iz2;
      const V4i in = __builtin_convertvector(inside, V4i);
      const __m128 z = _mm_blendv_ps(
          inf, (__m128) __builtin_convertvector(scale / (inside ? denom : one), V4f), (__m128)in);
      // Past the span the lane tests a pixel of its bounds with +inf (it stores back what it
      // read).
      const V4i xc = x < x_hi_i ? x : x_hi_i;
      LaneTest<0>(row0[0] + off + xc[0], z);
      LaneTest<1>(row0[1] + off + xc[1], z);
      LaneTest<2>(row0[2] + off + xc[2], z);
      LaneTest<3>(row0[3] + off + xc[3], z);
      rows |= in & (1 << r);
      first = in != 0 && x < first ? x : first;
      last = in != 0 && x > last ? x : last;
      w0 += b0;
      w1 += b1;
    }
  }
  for (int l = 0; l < 4; ++l) {
    const unsigned rl = static_cast<unsigned>(rows[l]);
    const int y1 = g.y[l] + __builtin_ctz(rl | 256u), y2 = g.y[l] + 31 - __builtin_clz(rl | 1u);
    WidenBy(written, rl != 0, first[l], y1, last[l], y2);
  }
}

const Deferred::DrawGroupFn Deferred::kDrawGroup[8] = {
    &DrawGroup<1>,     &DrawGroup<2>,     &DrawGroup<3>,     &DrawGroup<4>,
    &DrawWideGroup<5>, &DrawWideGroup<6>, &DrawWideGroup<7>, &DrawWideGroup<8>};
