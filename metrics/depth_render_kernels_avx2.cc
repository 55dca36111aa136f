// The AVX2 version of DepthRenderer's face loop (metrics/depth_render_kernels.h): four samples
// at a time. Compiled with -mavx2 -ffp-contract=off (metrics/CMakeLists.txt); intrinsics, GCC's
// generic vectors and plain C++ only, no inline function shared with other translation units.
//
// Every sample gets the IEEE operations of the portable version in their order: the row's
// weights at its first sample from RowSpan, then the weights stepped in sequence (w + b, then
// + b again, one addition per sample), w2 = (1 - w0) - w1, the denominator
// ((w0 iz0 + w1 iz1) + w2 iz2), one division, one rounding to float. So the images keep their
// bits. Where the portable version branches on a sample (a wide triangle's samples), this one
// computes every sample of the span and masks.
#include <immintrin.h>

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

}  // namespace

long DrawFacesAvx2(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
                   double back_sign, double depth_scale, float* depth, int width, int height,
                   int bounds[4]) {
  return DrawFaces(verts, n_vertices, faces, n_faces, back_sign, depth_scale, depth, width, height,
                   bounds);
}

}  // namespace posebench::depth_render_kernels
