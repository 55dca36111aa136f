// The portable version of DepthRenderer's face loop (metrics/depth_render_kernels.h): one
// sample at a time, and the run-time choice of a version.
#include "metrics/depth_render_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace posebench::depth_render_kernels {
namespace {

constexpr double kEps = -1e-9;  // edges inclusive

#include "metrics/depth_render_faces.inc"

// A wide triangle's samples are mostly inside its row span: the branch is predictable. A narrow
// triangle's few samples are in or out unpredictably, and a mispredicted branch costs more than
// the arithmetic: no branches there. A sample with a NaN weight counts as inside in both.
bool SampleRow(float* row, int /*width*/, int xa, int xb, double w0, double w1, const Triangle& t,
               double depth_scale, int* first, int* last) {
  const double b0 = t.b0, b1 = t.b1;
  const double* iz = t.iz;
  bool any = false;
  if (t.spans) {
    for (int x = xa; x <= xb; ++x, w0 += b0, w1 += b1) {
      const double w2 = 1.0 - w0 - w1;
      if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
      const float z = static_cast<float>(depth_scale / (w0 * iz[0] + w1 * iz[1] + w2 * iz[2]));
      float& d = row[x];
      d = (d == 0.0f || z < d) ? z : d;
      if (!any) *first = x;
      any = true;
      *last = x;
    }
    return any;
  }
  int first_x = 0, last_x = 0;
  for (int x = xa; x <= xb; ++x, w0 += b0, w1 += b1) {
    const double w2 = 1.0 - w0 - w1;
    const bool inside = !(w0 < kEps) & !(w1 < kEps) & !(w2 < kEps);
    const double denom = w0 * iz[0] + w1 * iz[1] + w2 * iz[2];
    const float z = static_cast<float>(depth_scale / (inside ? denom : 1.0));
    float& d = row[x];
    d = (inside & ((d == 0.0f) | (z < d))) ? z : d;
    first_x = (inside & !any) ? x : first_x;
    last_x = inside ? x : last_x;
    any |= inside;
  }
  *first = first_x;
  *last = last_x;
  return any;
}

// The portable version draws every triangle row by row.
bool DrawWhole(const Triangle& /*t*/, float* /*depth*/, int /*width*/, double /*depth_scale*/,
               int* /*written*/) {
  return false;
}

// Takes nothing: the faces are drawn in their order.
struct InOrder {
  InOrder(const ProjectedVertex* /*verts*/, int /*n_vertices*/, double /*depth_scale*/,
          float* /*depth*/, int /*width*/) {}
  bool Take(const Triangle& /*t*/, size_t /*face*/) { return false; }
  void Finish(int* /*bounds*/) {}
};

}  // namespace

bool ProjectPortable(const double* xyz, size_t n, const double r[9], const double t[3], double fx,
                     double fy, double cx, double cy, int width, int height, ProjectedVertex* out) {
  bool all_in_front = true;
  for (size_t i = 0; i < n; ++i) {
    const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    const double cam_x = ((r[0] * x + r[1] * y) + r[2] * z) + t[0];
    const double cam_y = ((r[3] * x + r[4] * y) + r[5] * z) + t[1];
    const double cam_z = (r[6] * x + (r[7] * y + r[8] * z)) + t[2];
    out[i] = {0.0, 0.0, 0.0, 0, 0, 0, 0};
    all_in_front = all_in_front && cam_z > 0;
    if (!(cam_z > 0)) continue;
    // Intrinsics::Project, shifted by half a pixel.
    const double u = (fx * cam_x / cam_z + cx) - 0.5, v = (fy * cam_y / cam_z + cy) - 0.5;
    if (!std::isfinite(u) || !std::isfinite(v)) {
      all_in_front = false;
      continue;
    }
    // Clamped first (ceil and floor commute with a clamp to integers), then rounded through
    // the integer conversion, which truncates: the same integers as std::ceil and std::floor,
    // without their library calls in an SSE2 build.
    const double uc = std::clamp(u, -1.0, static_cast<double>(width));
    const double vc = std::clamp(v, -1.0, static_cast<double>(height));
    const int tu = static_cast<int>(uc), tv = static_cast<int>(vc);
    out[i] = {u, v, 1.0 / cam_z, tu + (tu < uc), tu - (tu > uc), tv + (tv < vc), tv - (tv > vc)};
  }
  return all_in_front;
}

long DrawFacesPortable(const ProjectedVertex* verts, int n_vertices, const int* faces,
                       size_t n_faces, double back_sign, double depth_scale, float* depth,
                       int width, int height, int bounds[4], bool /*all_zero*/) {
  InOrder in_order(verts, n_vertices, depth_scale, depth, width);
  return DrawFacesFrom(0, verts, n_vertices, faces, n_faces, back_sign, depth_scale, depth, width,
                       height, bounds, in_order);
}

bool HasAvx2() {
#if defined(POSEBENCH_HAVE_AVX2_KERNELS)
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

#if !defined(POSEBENCH_HAVE_AVX2_KERNELS)
bool ProjectAvx2(const double* xyz, size_t n, const double r[9], const double t[3], double fx,
                 double fy, double cx, double cy, int width, int height, ProjectedVertex* out) {
  return ProjectPortable(xyz, n, r, t, fx, fy, cx, cy, width, height, out);
}

long DrawFacesAvx2(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
                   double back_sign, double depth_scale, float* depth, int width, int height,
                   int bounds[4], bool all_zero) {
  return DrawFacesPortable(verts, n_vertices, faces, n_faces, back_sign, depth_scale, depth, width,
                           height, bounds, all_zero);
}
#endif

ProjectFn SelectedProject() {
  const char* name = nullptr;
  SelectedDrawFaces(&name);
  return std::strcmp(name, "avx2") == 0 ? &ProjectAvx2 : &ProjectPortable;
}

DrawFacesFn SelectedDrawFaces(const char** name) {
  static const bool avx2 = [] {
    const char* env = std::getenv("POSEBENCH_SIMD");
    return HasAvx2() && !(env != nullptr && std::strcmp(env, "sse2") == 0);
  }();
#if defined(__x86_64__) || defined(_M_X64)
  constexpr const char* kPortable = "sse2";
#else
  constexpr const char* kPortable = "scalar";
#endif
  if (name != nullptr) *name = avx2 ? "avx2" : kPortable;
  return avx2 ? &DrawFacesAvx2 : &DrawFacesPortable;
}

}  // namespace posebench::depth_render_kernels
