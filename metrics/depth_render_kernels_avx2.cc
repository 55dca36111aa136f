// The AVX2 version of DepthRenderer's face loop (metrics/depth_render_kernels.h): four samples
// of a row at a time. Compiled with -mavx2 -ffp-contract=off (metrics/CMakeLists.txt); plain C++
// and GCC's generic vectors only, no inline function shared with other translation units.
#include "metrics/depth_render_kernels.h"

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

#include "metrics/depth_render_faces.inc"

}  // namespace

long DrawFacesAvx2(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
                   double back_sign, double depth_scale, float* depth, int width, int height,
                   int bounds[4]) {
  return DrawFaces(verts, n_vertices, faces, n_faces, back_sign, depth_scale, depth, width, height,
                   bounds);
}

}  // namespace posebench::depth_render_kernels
