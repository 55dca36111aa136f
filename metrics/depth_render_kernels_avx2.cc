// The AVX2 version of DepthRenderer's face loop (metrics/depth_render_kernels.h): four samples
// of a row at a time. Compiled with -mavx2 -ffp-contract=off (metrics/CMakeLists.txt); plain C++
// and GCC's generic vectors only, no inline function shared with other translation units.
#include "metrics/depth_render_kernels.h"

#include <immintrin.h>

namespace posebench::depth_render_kernels {
namespace {

constexpr double kEps = -1e-9;  // edges inclusive

typedef double V4d __attribute__((vector_size(32)));
typedef long long V4l __attribute__((vector_size(32)));
typedef float V4f __attribute__((vector_size(16)));
typedef int V4i __attribute__((vector_size(16)));

// Lane k of each step does, for sample xs + k, the IEEE operations of the portable SampleRow in
// its order: the weights stepped in sequence (w + b, then + b again), w2 = (1 - w0) - w1, the
// denominator ((w0 iz0 + w1 iz1) + w2 iz2), one division, one rounding to float. So the images
// keep their bits. `spans` is not needed: no branch depends on a sample.
bool SampleRow(float* row, int width, int xa, int xb, double w0, double w1, double b0, double b1,
               const double iz[3], double depth_scale, bool /*spans*/, int* first, int* last) {
  const V4d eps = {kEps, kEps, kEps, kEps}, one = {1.0, 1.0, 1.0, 1.0};
  const V4d iz0 = {iz[0], iz[0], iz[0], iz[0]}, iz1 = {iz[1], iz[1], iz[1], iz[1]},
            iz2 = {iz[2], iz[2], iz[2], iz[2]};
  const V4d scale = {depth_scale, depth_scale, depth_scale, depth_scale};
  const V4f zero = {0.0f, 0.0f, 0.0f, 0.0f};
  int first_x = -1, last_x = -1;
  for (int xs = xa; xs <= xb; xs += 4) {
    const double w0_1 = w0 + b0, w0_2 = w0_1 + b0, w0_3 = w0_2 + b0;
    const double w1_1 = w1 + b1, w1_2 = w1_1 + b1, w1_3 = w1_2 + b1;
    const V4d v0 = {w0, w0_1, w0_2, w0_3}, v1 = {w1, w1_1, w1_2, w1_3};
    w0 = w0_3 + b0;
    w1 = w1_3 + b1;
    const int n = xb - xs + 1 < 4 ? xb - xs + 1 : 4;  // the lanes among the row's samples
    const V4l valid = {-1, n > 1 ? -1 : 0, n > 2 ? -1 : 0, n > 3 ? -1 : 0};
    const V4d v2 = (one - v0) - v1;
    const V4l inside = ~(v0 < eps) & ~(v1 < eps) & ~(v2 < eps) & valid;
    const V4d denom = (v0 * iz0 + v1 * iz1) + v2 * iz2;
    const V4f z = __builtin_convertvector(scale / (inside ? denom : one), V4f);
    const V4i in = __builtin_convertvector(inside, V4i);
    float* at = row + xs;
    V4f d;
    float lanes[4];
    const bool whole = xs + 4 <= width;  // the four floats lie in the row
    if (whole) {
      __builtin_memcpy(&d, at, sizeof d);
    } else {
      for (int k = 0; k < 4; ++k) lanes[k] = k < n ? at[k] : 0.0f;
      __builtin_memcpy(&d, lanes, sizeof d);
    }
    const V4f out = (in & ((d == zero) | (z < d))) ? z : d;
    if (whole) {
      __builtin_memcpy(at, &out, sizeof out);
    } else {
      __builtin_memcpy(lanes, &out, sizeof out);
      for (int k = 0; k < n; ++k) at[k] = lanes[k];
    }
    // Without branches: whether a row's samples are inside is unpredictable.
    const unsigned mask =
        static_cast<unsigned>((in[0] & 1) | (in[1] & 2) | (in[2] & 4) | (in[3] & 8));
    const int lo = xs + __builtin_ctz(mask | 16u), hi = xs + 31 - __builtin_clz(mask | 1u);
    first_x = (first_x < 0 && mask != 0) ? lo : first_x;
    last_x = mask != 0 ? hi : last_x;
  }
  *first = first_x;
  *last = last_x;
  return first_x >= 0;
}

inline V4d Splat(double x) { return V4d{x, x, x, x}; }

// A triangle at most four samples wide, four rows at a time: lane r of a vector is row y0 + r,
// and the four columns x_lo + j are stepped as SampleRow steps its samples (the row's weights at
// x_lo, c + b x_lo with c = a + e y, then + b once per column), so every sample gets the same
// operations in the same order as there. No branch depends on a sample, a row or a column:
// the rows past y_hi and the columns past x_hi are masked (a row past y_hi stands for row y0,
// stored back unchanged after it).
bool DrawNarrow(float* depth, int width, int x_lo, int x_hi, int y_lo, int y_hi, double a0,
                double b0, double e0, double a1, double b1, double e1, const double iz[3],
                double depth_scale, int written[4]) {
  if (x_lo + 4 > width) return false;  // the four columns would cross the row's end
  const V4d eps = Splat(kEps), one = Splat(1.0), iz0 = Splat(iz[0]), iz1 = Splat(iz[1]),
            iz2 = Splat(iz[2]), scale = Splat(depth_scale), b0v = Splat(b0), b1v = Splat(b1);
  const V4d start0 = Splat(b0 * x_lo), start1 = Splat(b1 * x_lo);
  const int nx = x_hi - x_lo + 1;
  const V4l all = {-1, -1, -1, -1}, none = {0, 0, 0, 0};
  const V4l col_valid[4] = {all, nx > 1 ? all : none, nx > 2 ? all : none, nx > 3 ? all : none};
  for (int y0 = y_lo; y0 <= y_hi; y0 += 4) {
    const int ny = y_hi - y0 + 1 < 4 ? y_hi - y0 + 1 : 4;
    const V4d y = {static_cast<double>(y0), static_cast<double>(y0 + 1),
                   static_cast<double>(y0 + 2), static_cast<double>(y0 + 3)};
    const V4l row_valid = {-1, ny > 1 ? -1 : 0, ny > 2 ? -1 : 0, ny > 3 ? -1 : 0};
    V4d w0 = (Splat(a0) + Splat(e0) * y) + start0, w1 = (Splat(a1) + Splat(e1) * y) + start1;
    __m128 z[4], in[4];
    int m[4];
    for (int j = 0; j < 4; ++j) {
      const V4d w2 = (one - w0) - w1;
      const V4l inside = ~(w0 < eps) & ~(w1 < eps) & ~(w2 < eps) & row_valid & col_valid[j];
      const V4d denom = (w0 * iz0 + w1 * iz1) + w2 * iz2;
      z[j] = (__m128) __builtin_convertvector(scale / (inside ? denom : one), V4f);
      in[j] = (__m128) __builtin_convertvector(inside, V4i);
      m[j] = _mm256_movemask_pd((__m256d)inside);
      w0 += b0v;
      w1 += b1v;
    }
    // Columns by row to rows by column.
    _MM_TRANSPOSE4_PS(z[0], z[1], z[2], z[3]);
    _MM_TRANSPOSE4_PS(in[0], in[1], in[2], in[3]);
    for (int r = 0; r < 4; ++r) {
      float* at = depth + static_cast<size_t>(r < ny ? y0 + r : y0) * static_cast<size_t>(width) +
                  static_cast<size_t>(x_lo);
      const __m128 d = _mm_loadu_ps(at);
      const __m128 take =
          _mm_and_ps(in[r], _mm_or_ps(_mm_cmpeq_ps(d, _mm_setzero_ps()), _mm_cmplt_ps(z[r], d)));
      _mm_storeu_ps(at, _mm_blendv_ps(d, z[r], take));
    }
    const unsigned rows = static_cast<unsigned>(m[0] | m[1] | m[2] | m[3]);
    const unsigned cols =
        static_cast<unsigned>((m[0] != 0) | (m[1] != 0) << 1 | (m[2] != 0) << 2 | (m[3] != 0) << 3);
    const int cx1 = x_lo + __builtin_ctz(cols | 16u), cx2 = x_lo + 31 - __builtin_clz(cols | 1u);
    const int cy1 = y0 + __builtin_ctz(rows | 16u), cy2 = y0 + 31 - __builtin_clz(rows | 1u);
    written[0] = rows != 0 && cx1 < written[0] ? cx1 : written[0];
    written[2] = rows != 0 && cx2 > written[2] ? cx2 : written[2];
    written[1] = rows != 0 && cy1 < written[1] ? cy1 : written[1];
    written[3] = rows != 0 ? cy2 : written[3];
  }
  return true;
}

#include "metrics/depth_render_faces.inc"

}  // namespace

long DrawFacesAvx2(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
                   double back_sign, double depth_scale, float* depth, int width, int height,
                   int bounds[4]) {
  return DrawFaces(verts, n_vertices, faces, n_faces, back_sign, depth_scale, depth, width, height,
                   bounds);
}

}  // namespace posebench::depth_render_kernels
