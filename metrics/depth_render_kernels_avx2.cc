// The AVX2 version of DepthRenderer's projection and face loop (metrics/depth_render_kernels.h):
// four vertices, four faces' set-up and four samples at a time; the triangles of at most 8 x 8
// samples in groups of four, out of the faces' order (depth_render_groups_avx2.inc, where that
// cannot change the image), larger ones four rows at a time. Compiled with -mavx2
// -ffp-contract=off (metrics/CMakeLists.txt); intrinsics, GCC's generic vectors and plain C++
// only, no inline function shared with other translation units.
//
// Every sample gets the IEEE operations of the portable version in their order: the row's
// weights at its first sample from RowSpan, then the weights stepped in sequence (w + b, then
// + b again, one addition per sample), w2 = (1 - w0) - w1, the denominator
// ((w0 iz0 + w1 iz1) + w2 iz2), one division, one rounding to float. So the images keep their
// bits. Where the portable version branches on a sample (a wide triangle's samples), this one
// computes every sample of the span and masks.
#include <immintrin.h>

#include <cstddef>

#include "metrics/depth_render_kernels.h"

namespace posebench::depth_render_kernels {
namespace {

constexpr double kEps = -1e-9;  // edges inclusive
constexpr double kInf = __builtin_inf();

#include "metrics/depth_render_faces.inc"

typedef double V4d __attribute__((vector_size(32)));
typedef long long V4l __attribute__((vector_size(32)));
typedef float V4f __attribute__((vector_size(16)));
typedef int V4i __attribute__((vector_size(16)));

inline V4d Splat(double x) { return V4d{x, x, x, x}; }

// The constants of a triangle's samples, as vectors.
struct Lanes {
  V4d eps, one, iz0, iz1, iz2, scale, b0, b1;
  explicit Lanes(const Triangle& t, double depth_scale)
      : eps(Splat(kEps)),
        one(Splat(1.0)),
        iz0(Splat(t.iz[0])),
        iz1(Splat(t.iz[1])),
        iz2(Splat(t.iz[2])),
        scale(Splat(depth_scale)),
        b0(Splat(t.b0)),
        b1(Splat(t.b1)) {}
};

// Four samples with weights w0, w1 (lane by lane; `valid` masks the lanes to test): their depth
// (as 4 floats) and whether each is inside (all ones or 0, as 4 floats, and returned as 4
// 64-bit lanes).
inline V4l Samples(const Lanes& c, V4d w0, V4d w1, V4l valid, __m128* z, __m128* in) {
  const V4d w2 = (c.one - w0) - w1;
  const V4l inside = ~(w0 < c.eps) & ~(w1 < c.eps) & ~(w2 < c.eps) & valid;
  const V4d denom = (w0 * c.iz0 + w1 * c.iz1) + w2 * c.iz2;
  *z = (__m128) __builtin_convertvector(c.scale / (inside ? denom : c.one), V4f);
  *in = (__m128) __builtin_convertvector(inside, V4i);
  return inside;
}

// The depth test of four pixels at `at` with the samples' depths z where `in`.
inline void Store(float* at, __m128 z, __m128 in) {
  const __m128 d = _mm_loadu_ps(at);
  const __m128 take =
      _mm_and_ps(in, _mm_or_ps(_mm_cmpeq_ps(d, _mm_setzero_ps()), _mm_cmplt_ps(z, d)));
  _mm_storeu_ps(at, _mm_blendv_ps(d, z, take));
}

// Widens written = {x1, y1, x2, y2} by the samples `mask` (bit k: x0 + k) of row y, without
// branches (whether a row of a small triangle holds a sample is unpredictable).
inline void Widen(int written[4], unsigned mask, int x0, int y) {
  const int lo = x0 + __builtin_ctz(mask | 16u), hi = x0 + 31 - __builtin_clz(mask | 1u);
  written[0] = mask != 0 && lo < written[0] ? lo : written[0];
  written[2] = mask != 0 && hi > written[2] ? hi : written[2];
  written[1] = mask != 0 && y < written[1] ? y : written[1];
  written[3] = mask != 0 && y > written[3] ? y : written[3];
}

// A triangle at most four samples wide (not spans: every row tests x_lo .. x_hi), four rows at a
// time: lane r of a vector is row y0 + r, and the four columns are stepped as SampleRow steps
// its samples. The rows past y_hi are masked and stand for row y0 (stored back unchanged after
// it), the columns past x_hi are masked.
inline __attribute__((always_inline)) bool DrawNarrow(const Triangle& t, float* depth, int width,
                                                      double depth_scale, int written[4]) {
  if (t.x_lo + 4 > width) return false;  // the four columns would cross the row's end
  const Lanes c(t, depth_scale);
  const V4d start0 = Splat(t.b0 * t.x_lo), start1 = Splat(t.b1 * t.x_lo);
  const int nx = t.x_hi - t.x_lo + 1;
  const V4l all = {-1, -1, -1, -1}, none = {0, 0, 0, 0};
  const V4l col_valid[4] = {all, nx > 1 ? all : none, nx > 2 ? all : none, nx > 3 ? all : none};
  for (int y0 = t.y_lo; y0 <= t.y_hi; y0 += 4) {
    const int ny = t.y_hi - y0 + 1 < 4 ? t.y_hi - y0 + 1 : 4;
    const V4d y = {static_cast<double>(y0), static_cast<double>(y0 + 1),
                   static_cast<double>(y0 + 2), static_cast<double>(y0 + 3)};
    const V4l row_valid = {-1, ny > 1 ? -1 : 0, ny > 2 ? -1 : 0, ny > 3 ? -1 : 0};
    // RowSpan's weights at x_lo: (a + e y) + b x_lo.
    V4d w0 = (Splat(t.a0) + Splat(t.e0) * y) + start0;
    V4d w1 = (Splat(t.a1) + Splat(t.e1) * y) + start1;
    __m128 z[4], in[4];
    int m[4];
    for (int j = 0; j < 4; ++j) {
      Samples(c, w0, w1, row_valid & col_valid[j], &z[j], &in[j]);
      m[j] = _mm_movemask_ps(in[j]);
      w0 += c.b0;
      w1 += c.b1;
    }
    _MM_TRANSPOSE4_PS(z[0], z[1], z[2], z[3]);  // columns by row to rows by column
    _MM_TRANSPOSE4_PS(in[0], in[1], in[2], in[3]);
    for (int r = 0; r < 4; ++r) {
      const int row = r < ny ? y0 + r : y0;
      Store(depth + static_cast<size_t>(row) * static_cast<size_t>(width) +
                static_cast<size_t>(t.x_lo),
            z[r], in[r]);
    }
    // The samples inside: rows (bit r: a sample of row y0 + r), columns (bit j: of x_lo + j).
    const unsigned rows = static_cast<unsigned>(m[0] | m[1] | m[2] | m[3]);
    const unsigned cols =
        static_cast<unsigned>((m[0] != 0) | (m[1] != 0) << 1 | (m[2] != 0) << 2 | (m[3] != 0) << 3);
    const int cx1 = t.x_lo + __builtin_ctz(cols | 16u),
              cx2 = t.x_lo + 31 - __builtin_clz(cols | 1u);
    const int cy1 = y0 + __builtin_ctz(rows | 16u), cy2 = y0 + 31 - __builtin_clz(rows | 1u);
    written[0] = rows != 0 && cx1 < written[0] ? cx1 : written[0];
    written[2] = rows != 0 && cx2 > written[2] ? cx2 : written[2];
    written[1] = rows != 0 && cy1 < written[1] ? cy1 : written[1];
    written[3] = rows != 0 ? cy2 : written[3];
  }
  return true;
}

// A wide triangle, four rows at a time: each row's span from RowSpan (its own first sample,
// weights and length), lane r of a vector stepping row y0 + r's samples four columns at a time
// as SampleRow steps them; a row whose last four samples would cross the row's end is drawn by
// SampleRow. Lanes past a row's span are masked (their stores go to a scratch).
__attribute__((noinline)) bool DrawWide(const Triangle& t, float* depth, int width,
                                        double depth_scale, int written[4]) {
  const Lanes c(t, depth_scale);
  float scratch[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (int y0 = t.y_lo; y0 <= t.y_hi; y0 += 4) {
    int xa[4], len[4] = {0, 0, 0, 0};
    double s0[4] = {0, 0, 0, 0}, s1[4] = {0, 0, 0, 0};
    int blocks = 0;
    for (int r = 0; r < 4 && y0 + r <= t.y_hi; ++r) {
      int xb;
      if (!RowSpan(t, y0 + r, &xa[r], &xb, &s0[r], &s1[r]) || xb < xa[r]) continue;
      const int n = xb - xa[r] + 1, nb = (n + 3) / 4;
      if (xa[r] + 4 * nb > width) {
        int first = 0, last = 0;
        float* row = depth + static_cast<size_t>(y0 + r) * static_cast<size_t>(width);
        if (SampleRow(row, width, xa[r], xb, s0[r], s1[r], t, depth_scale, &first, &last)) {
          Widen(written, 1u, first, y0 + r);
          Widen(written, 1u, last, y0 + r);
        }
        continue;
      }
      len[r] = n;
      blocks = nb > blocks ? nb : blocks;
    }
    V4d w0 = {s0[0], s0[1], s0[2], s0[3]}, w1 = {s1[0], s1[1], s1[2], s1[3]};
    const V4d lens = {static_cast<double>(len[0]), static_cast<double>(len[1]),
                      static_cast<double>(len[2]), static_cast<double>(len[3])};
    const V4d x_first = {static_cast<double>(xa[0]), static_cast<double>(xa[1]),
                         static_cast<double>(xa[2]), static_cast<double>(xa[3])};
    // Each row's first and last x inside (+inf and -inf while none), lane by lane.
    V4d first = Splat(kInf), last = Splat(-kInf);
    for (int g = 0; g < blocks; ++g) {
      __m128 z[4], in[4];
      for (int j = 0; j < 4; ++j) {
        const V4d column = Splat(4.0 * g + j);
        const V4l inside = Samples(c, w0, w1, column < lens, &z[j], &in[j]);
        const V4d x = x_first + column;
        first = (inside & (first == Splat(kInf))) ? x : first;
        last = inside ? x : last;
        w0 += c.b0;
        w1 += c.b1;
      }
      _MM_TRANSPOSE4_PS(z[0], z[1], z[2], z[3]);
      _MM_TRANSPOSE4_PS(in[0], in[1], in[2], in[3]);
      for (int r = 0; r < 4; ++r) {
        const bool here = 4 * g < len[r];
        Store(here ? depth + static_cast<size_t>(y0 + r) * static_cast<size_t>(width) +
                         static_cast<size_t>(xa[r] + 4 * g)
                   : scratch,
              z[r], in[r]);
      }
    }
    const unsigned rows = static_cast<unsigned>(_mm256_movemask_pd((__m256d)(first < Splat(kInf))));
    if (rows != 0) {
      double lo = first[0], hi = last[0];
      for (int r = 1; r < 4; ++r) {
        lo = first[r] < lo ? first[r] : lo;
        hi = last[r] > hi ? last[r] : hi;
      }
      Widen(written, 1u, static_cast<int>(lo), y0 + __builtin_ctz(rows));
      Widen(written, 1u, static_cast<int>(hi), y0 + 31 - __builtin_clz(rows));
    }
  }
  return true;
}

// One row, four samples at a time (a row the whole-triangle paths leave: one whose last four
// samples would cross the row's end).
bool SampleRow(float* row, int width, int xa, int xb, double w0, double w1, const Triangle& t,
               double depth_scale, int* first, int* last) {
  const Lanes c(t, depth_scale);
  int first_x = -1, last_x = -1;
  for (int xs = xa; xs <= xb; xs += 4) {
    const double w0_1 = w0 + t.b0, w0_2 = w0_1 + t.b0, w0_3 = w0_2 + t.b0;
    const double w1_1 = w1 + t.b1, w1_2 = w1_1 + t.b1, w1_3 = w1_2 + t.b1;
    const V4d v0 = {w0, w0_1, w0_2, w0_3}, v1 = {w1, w1_1, w1_2, w1_3};
    w0 = w0_3 + t.b0;
    w1 = w1_3 + t.b1;
    const int n = xb - xs + 1 < 4 ? xb - xs + 1 : 4;  // the lanes among the row's samples
    const V4l valid = {-1, n > 1 ? -1 : 0, n > 2 ? -1 : 0, n > 3 ? -1 : 0};
    __m128 z, in;
    Samples(c, v0, v1, valid, &z, &in);
    float* at = row + xs;
    if (xs + 4 <= width) {
      Store(at, z, in);
    } else {  // the four floats would cross the row's end
      float lanes[4] = {0.0f, 0.0f, 0.0f, 0.0f};
      for (int k = 0; k < n; ++k) lanes[k] = at[k];
      Store(lanes, z, in);
      for (int k = 0; k < n; ++k) at[k] = lanes[k];
    }
    const unsigned mask = static_cast<unsigned>(_mm_movemask_ps(in));
    const int lo = xs + __builtin_ctz(mask | 16u), hi = xs + 31 - __builtin_clz(mask | 1u);
    first_x = (first_x < 0 && mask != 0) ? lo : first_x;
    last_x = mask != 0 ? hi : last_x;
  }
  *first = first_x;
  *last = last_x;
  return first_x >= 0;
}

inline __attribute__((always_inline)) bool DrawWhole(const Triangle& t, float* depth, int width,
                                                     double depth_scale, int written[4]) {
  return t.spans ? DrawWide(t, depth, width, depth_scale, written)
                 : DrawNarrow(t, depth, width, depth_scale, written);
}

// Four faces' vertices, lane by face: u, v and 1/z of vertex k of face l (f[l]: its three
// indices), each vertex's first 32 bytes in one load and a 4 x 4 transpose.
struct Four {
  V4d u[3], v[3], z[3];
};
inline Four LoadFour(const ProjectedVertex* verts, const int* const f[4]) {
  Four q;
  for (int k = 0; k < 3; ++k) {
    const auto row = [&](int l) {
      return _mm256_loadu_pd(reinterpret_cast<const double*>(verts + f[l][k]));
    };
    const __m256d r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    q.u[k] = (V4d)_mm256_permute2f128_pd(t0, t2, 0x20);
    q.v[k] = (V4d)_mm256_permute2f128_pd(t1, t3, 0x20);
    q.z[k] = (V4d)_mm256_permute2f128_pd(t0, t2, 0x31);
  }
  return q;
}

inline V4d VMin(V4d a, V4d b) { return (V4d)_mm256_min_pd((__m256d)a, (__m256d)b); }
inline V4d VMax(V4d a, V4d b) { return (V4d)_mm256_max_pd((__m256d)a, (__m256d)b); }

// SetUpBounds' signed area, lane by face.
inline V4d Area(const Four& q) {
  return (q.u[1] - q.u[0]) * (q.v[2] - q.v[0]) - (q.v[1] - q.v[0]) * (q.u[2] - q.u[0]);
}
// The first column and row of the faces' bounds in the image (SetUpBounds' x_lo, y_lo, as
// doubles: the ceiling of the smallest u is the smallest of the ceilings).
inline V4d FirstColumn(const Four& q) {
  return VMax(Splat(0.0), (V4d)_mm256_ceil_pd((__m256d)VMin(VMin(q.u[0], q.u[1]), q.u[2])));
}
inline V4d FirstRow(const Four& q) {
  return VMax(Splat(0.0), (V4d)_mm256_ceil_pd((__m256d)VMin(VMin(q.v[0], q.v[1]), q.v[2])));
}

// Four set-up triangles, lane by triangle: SetUpWeights' coefficients and 1/z, the first sample.
struct Lanes4 {
  V4d a0, b0, e0, a1, b1, e1, iz0, iz1, iz2;
  V4i x, y;
};
inline void Weights(const Four& q, V4d area, Lanes4* w) {
  const V4d inv_area = Splat(1.0) / area;
  const V4d u0 = q.u[0], u1 = q.u[1], u2 = q.u[2], v0 = q.v[0], v1 = q.v[1], v2 = q.v[2];
  w->a0 = (u1 * v2 - u2 * v1) * inv_area, w->b0 = (v1 - v2) * inv_area;
  w->e0 = (u2 - u1) * inv_area;
  w->a1 = (u2 * v0 - u0 * v2) * inv_area, w->b1 = (v2 - v0) * inv_area;
  w->e1 = (u0 - u2) * inv_area;
  w->iz0 = q.z[0], w->iz1 = q.z[1], w->iz2 = q.z[2];
}

#include "metrics/depth_render_groups_avx2.inc"

}  // namespace

// ProjectedVertex as five doubles: u, v, iz, then (cu, fu) and (cv, fv) as 8 bytes each.
static_assert(sizeof(ProjectedVertex) == 5 * sizeof(double) && offsetof(ProjectedVertex, v) == 8 &&
              offsetof(ProjectedVertex, iz) == 16 && offsetof(ProjectedVertex, cu) == 24 &&
              offsetof(ProjectedVertex, fu) == 28 && offsetof(ProjectedVertex, cv) == 32 &&
              offsetof(ProjectedVertex, fv) == 36);

bool ProjectAvx2(const double* xyz, size_t n, const double r[9], const double t[3], double fx,
                 double fy, double cx, double cy, int width, int height, ProjectedVertex* out) {
  const auto splat = [](double x) { return _mm256_set1_pd(x); };
  const __m256d r0 = splat(r[0]), r1 = splat(r[1]), r2 = splat(r[2]), r3 = splat(r[3]),
                r4 = splat(r[4]), r5 = splat(r[5]), r6 = splat(r[6]), r7 = splat(r[7]),
                r8 = splat(r[8]), t0 = splat(t[0]), t1 = splat(t[1]), t2 = splat(t[2]);
  const __m256d vfx = splat(fx), vfy = splat(fy), vcx = splat(cx), vcy = splat(cy);
  const __m256d half = splat(0.5), zero = _mm256_setzero_pd(), one = splat(1.0);
  const __m256d lo = splat(-1.0), hi_u = splat(width), hi_v = splat(height);
  const __m256d inf = splat(kInf), sign = splat(-0.0), minus_one = splat(-1.0);
  const auto mul = [](__m256d a, __m256d b) { return _mm256_mul_pd(a, b); };
  const auto add = [](__m256d a, __m256d b) { return _mm256_add_pd(a, b); };
  // A 64-bit lane mask as 32-bit lanes: -1.0's bits where set convert to -1, 0 elsewhere.
  const auto mask32 = [&](__m256d m) { return _mm256_cvtpd_epi32(_mm256_and_pd(m, minus_one)); };
  bool all_in_front = true;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    // Four vertices' x y z (12 doubles) to x, y and z lane by vertex.
    const double* p = xyz + 3 * i;
    const auto pair = [&](int a, int b) {
      return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + a)), _mm_loadu_pd(p + b),
                                  1);
    };
    const __m256d m03 = pair(0, 6), m14 = pair(2, 8), m25 = pair(4, 10);  // x0 y0 x2 y2, ...
    const __m256d x = _mm256_shuffle_pd(m03, m14, 0b1010);
    const __m256d y = _mm256_shuffle_pd(m03, m25, 0b0101);
    const __m256d z = _mm256_shuffle_pd(m14, m25, 0b1010);
    const __m256d cam_x = add(add(add(mul(r0, x), mul(r1, y)), mul(r2, z)), t0);
    const __m256d cam_y = add(add(add(mul(r3, x), mul(r4, y)), mul(r5, z)), t1);
    const __m256d cam_z = add(add(mul(r6, x), add(mul(r7, y), mul(r8, z))), t2);
    const __m256d front = _mm256_cmp_pd(cam_z, zero, _CMP_GT_OQ);
    const __m256d u = _mm256_sub_pd(add(_mm256_div_pd(mul(vfx, cam_x), cam_z), vcx), half);
    const __m256d v = _mm256_sub_pd(add(_mm256_div_pd(mul(vfy, cam_y), cam_z), vcy), half);
    const __m256d finite = _mm256_and_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign, u), inf, _CMP_LT_OQ),
                                         _mm256_cmp_pd(_mm256_andnot_pd(sign, v), inf, _CMP_LT_OQ));
    const __m256d ok = _mm256_and_pd(front, finite);
    all_in_front = all_in_front && _mm256_movemask_pd(ok) == 0xf;
    // std::clamp of a finite value, then the integer conversion's ceil and floor.
    const __m256d uc = _mm256_min_pd(_mm256_max_pd(u, lo), hi_u);
    const __m256d vc = _mm256_min_pd(_mm256_max_pd(v, lo), hi_v);
    const __m128i tu = _mm256_cvttpd_epi32(uc), tv = _mm256_cvttpd_epi32(vc);
    const __m256d tud = _mm256_cvtepi32_pd(tu), tvd = _mm256_cvtepi32_pd(tv);
    const __m128i ok32 = mask32(ok);
    const __m128i cu = _mm_sub_epi32(tu, mask32(_mm256_cmp_pd(tud, uc, _CMP_LT_OQ)));
    const __m128i fu = _mm_add_epi32(tu, mask32(_mm256_cmp_pd(tud, uc, _CMP_GT_OQ)));
    const __m128i cv = _mm_sub_epi32(tv, mask32(_mm256_cmp_pd(tvd, vc, _CMP_LT_OQ)));
    const __m128i fv = _mm_add_epi32(tv, mask32(_mm256_cmp_pd(tvd, vc, _CMP_GT_OQ)));
    // A vertex behind the camera or with a projection that is not finite: all zeros. The four
    // ProjectedVertex {u, v, iz, cu, fu, cv, fv} written as a 4 x 4 transpose of u, v, iz and
    // (cu, fu) (32 bytes each), then (cv, fv).
    const __m256d um = _mm256_and_pd(u, ok), vm = _mm256_and_pd(v, ok);
    const __m256d izm = _mm256_and_pd(_mm256_div_pd(one, cam_z), ok);
    const __m128i cum = _mm_and_si128(cu, ok32), fum = _mm_and_si128(fu, ok32);
    const __m128i cvm = _mm_and_si128(cv, ok32), fvm = _mm_and_si128(fv, ok32);
    const __m256d cf_u = _mm256_castsi256_pd(
        _mm256_setr_m128i(_mm_unpacklo_epi32(cum, fum), _mm_unpackhi_epi32(cum, fum)));
    const __m128i cf_v01 = _mm_unpacklo_epi32(cvm, fvm), cf_v23 = _mm_unpackhi_epi32(cvm, fvm);
    const __m256d s0 = _mm256_unpacklo_pd(um, vm), s1 = _mm256_unpackhi_pd(um, vm);
    const __m256d s2 = _mm256_unpacklo_pd(izm, cf_u), s3 = _mm256_unpackhi_pd(izm, cf_u);
    double* o = reinterpret_cast<double*>(out + i);
    _mm256_storeu_pd(o, _mm256_permute2f128_pd(s0, s2, 0x20));
    _mm256_storeu_pd(o + 5, _mm256_permute2f128_pd(s1, s3, 0x20));
    _mm256_storeu_pd(o + 10, _mm256_permute2f128_pd(s0, s2, 0x31));
    _mm256_storeu_pd(o + 15, _mm256_permute2f128_pd(s1, s3, 0x31));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(o + 4), cf_v01);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(o + 9), _mm_srli_si128(cf_v01, 8));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(o + 14), cf_v23);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(o + 19), _mm_srli_si128(cf_v23, 8));
  }
  if (i < n) {
    all_in_front =
        ProjectPortable(xyz + 3 * i, n - i, r, t, fx, fy, cx, cy, width, height, out + i) &&
        all_in_front;
  }
  return all_in_front;
}

namespace {

// Faces face .. face + 3 set up at once, lane by lane with DrawFacesFrom's operations (the bounds
// as doubles: the ceiling of the smallest u is the smallest of the ceilings, and so on; only
// while deferred.on(), every vertex a face can use being finite), each then taken or drawn as
// DrawFacesFrom does; false (nothing drawn) when one of them has a vertex index out of range.
bool SetUpFour(size_t face, const ProjectedVertex* verts, int n_vertices, const int* faces,
               double back_sign, double depth_scale, float* depth, int width, int height,
               int bounds[4], Deferred& deferred) {
  const int* f = faces + 3 * face;
  // The twelve indices in range: none above n_vertices - 1 as unsigned (a negative one wraps).
  const __m128i last = _mm_set1_epi32(n_vertices - 1);
  __m128i in_range = _mm_set1_epi32(-1);
  for (int k = 0; k < 3; ++k) {
    const __m128i i = _mm_loadu_si128(reinterpret_cast<const __m128i*>(f + 4 * k));
    in_range = _mm_and_si128(in_range, _mm_cmpeq_epi32(_mm_min_epu32(i, last), i));
  }
  if (_mm_movemask_epi8(in_range) != 0xffff) return false;
  // Vertex k of the four faces: each vertex's u, v, 1/z (and 8 bytes of its bounds) in one load,
  // then a 4 x 4 transpose to u, v, 1/z lane by face.
  const int* const fl[4] = {f, f + 3, f + 6, f + 9};
  const Four q = LoadFour(verts, fl);
  const V4d zero = Splat(0.0);
  const V4d x_lo = FirstColumn(q), y_lo = FirstRow(q);
  const V4d x_hi =
      VMin(Splat(width - 1), (V4d)_mm256_floor_pd((__m256d)VMax(VMax(q.u[0], q.u[1]), q.u[2])));
  const V4d y_hi =
      VMin(Splat(height - 1), (V4d)_mm256_floor_pd((__m256d)VMax(VMax(q.v[0], q.v[1]), q.v[2])));
  const V4d area = Area(q);
  const V4d abs_area = (V4d)_mm256_andnot_pd(_mm256_set1_pd(-0.0), (__m256d)area);
  const V4l drawn = (q.z[0] > zero) & (q.z[1] > zero) & (q.z[2] > zero) & (x_lo <= x_hi) &
                    (y_lo <= y_hi) & (abs_area >= Splat(1e-12)) & ~(Splat(back_sign) * area > zero);
  const unsigned mask = static_cast<unsigned>(_mm256_movemask_pd((__m256d)drawn));
  if (mask == 0) return true;
  const V4i xl = __builtin_convertvector(x_lo, V4i), xh = __builtin_convertvector(x_hi, V4i),
            yl = __builtin_convertvector(y_lo, V4i), yh = __builtin_convertvector(y_hi, V4i);
  const V4i nx = xh - xl, ny = yh - yl;
  const V4i small_lanes = (nx <= 7) & (ny <= 7) & __builtin_convertvector(drawn, V4i);
  const unsigned small = static_cast<unsigned>(_mm_movemask_ps((__m128)small_lanes));
  // The small ones go to the buffers of their sizes by face (their weights are computed again
  // when drawn, from the same vertices by the same operations); the others are drawn now.
  alignas(16) int size[4];
  *reinterpret_cast<V4i*>(size) = small_lanes ? nx * 8 + ny : V4i{} + Deferred::kClasses;
  deferred.TakeFour(size, static_cast<int>(face));
  unsigned large = mask & ~small;
  if (large == 0) return true;
  Lanes4 w;
  Weights(q, area, &w);
  while (large != 0) {
    const int l = __builtin_ctz(large);
    large &= large - 1;
    Triangle t;
    t.x_lo = xl[l], t.x_hi = xh[l], t.y_lo = yl[l], t.y_hi = yh[l];
    t.a0 = w.a0[l], t.b0 = w.b0[l], t.e0 = w.e0[l], t.a1 = w.a1[l], t.b1 = w.b1[l], t.e1 = w.e1[l];
    t.iz[0] = w.iz0[l], t.iz[1] = w.iz1[l], t.iz[2] = w.iz2[l];
    t.spans = t.x_hi - t.x_lo > 3;
    DrawTriangle(t, depth, width, depth_scale, bounds);
  }
  return true;
}

}  // namespace

long DrawFacesAvx2(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
                   double back_sign, double depth_scale, float* depth, int width, int height,
                   int bounds[4], bool all_zero) {
  Deferred deferred(verts, n_vertices, faces, n_faces, depth_scale, depth, width, height, all_zero);
  size_t face = 0;
  if (deferred.on()) {
    for (; face + 4 <= n_faces; face += 4) {
      if (!SetUpFour(face, verts, n_vertices, faces, back_sign, depth_scale, depth, width, height,
                     bounds, deferred)) {
        break;  // an index out of range: DrawFacesFrom finds and returns it
      }
    }
  }
  return DrawFacesFrom(face, verts, n_vertices, faces, n_faces, back_sign, depth_scale, depth,
                       width, height, bounds, deferred);
}

}  // namespace posebench::depth_render_kernels
