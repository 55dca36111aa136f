// Internal to metrics/depth_render.cc: DepthRenderer's projection and loop over the faces, in a
// portable version (scalar: SSE2 on x86-64, the faces in their order) and an AVX2 version (four
// vertices, faces or samples at a time; small triangles in groups out of order), chosen
// at run time as the ModelIndex kernels are (metrics/model_index_kernels.h: POSEBENCH_SIMD=sse2
// forces the portable one).
//
// Both versions are one loop, metrics/depth_render_faces.inc, included inside an anonymous
// namespace by depth_render_kernels.cc and depth_render_kernels_avx2.cc (compiled with -mavx2
// and -ffp-contract=off), each with its own SampleRow; this header holds plain declarations only
// (no inline function is shared between the two kinds of translation unit: the linker could keep
// the AVX2 copy for every caller). Every sample gets the same IEEE operations in the same order in
// both versions, and the AVX2 one draws out of order only where the order cannot change a pixel
// (depth_render_groups_avx2.inc), so the images are equal bit for bit
// (depth_render_kernels_test.cc and depth_render_test.cc check it).
#pragma once

#include <cstddef>

namespace posebench::depth_render_kernels {

// A vertex projected to the image (depth_render.h, DepthRenderer::Draw).
struct ProjectedVertex {
  double u, v;         // image point minus (0.5, 0.5): pixel (x, y) samples (x, y) here
  double iz;           // 1 / camera z; 0 when z <= 0 (or the projection is not finite)
  int cu, fu, cv, fv;  // ceil and floor of u and v, clamped to [-1, width] and [-1, height]
};

// Projects n vertices (model frame, x y z each: 3 n doubles) by the rotation r (row-major) and
// translation t and the intrinsics into out, as DepthRenderer::Draw describes (a vertex at
// z <= 0 or with a projection that is not finite is all zeros); returns whether every vertex is
// in front of the camera with a finite projection. The camera point is computed as Eigen
// computes Rigid3 * x in a default (SSE2) build: x and y as ((r0 x + r1 y) + r2 z) + t, z as
// (r6 x + (r7 y + r8 z)) + t, so the images are those of the code before this function.
using ProjectFn = bool (*)(const double* xyz, size_t n, const double r[9], const double t[3],
                           double fx, double fy, double cx, double cy, int width, int height,
                           ProjectedVertex* out);
bool ProjectPortable(const double* xyz, size_t n, const double r[9], const double t[3], double fx,
                     double fy, double cx, double cy, int width, int height, ProjectedVertex* out);
// Only call it when HasAvx2(); where the build has no AVX2 version it is the portable one.
bool ProjectAvx2(const double* xyz, size_t n, const double r[9], const double t[3], double fx,
                 double fy, double cx, double cy, int width, int height, ProjectedVertex* out);
// The version DepthRenderer runs, chosen with SelectedDrawFaces'.
ProjectFn SelectedProject();

// Draws the n_faces faces (three vertex indices each, `faces` holds 3 n_faces ints) into the
// width x height row-major image `depth` with the depth test, skipping a face whose signed area
// times back_sign is positive (0: none skipped). bounds = {x1, y1, x2, y2} of the pixels written
// is widened to hold them (x2 < x1: empty). `all_zero`: every pixel of `depth` holds +0.0f (a
// cleared image; the AVX2 version then need not read the image before drawing out of order);
// false promises nothing. Returns -1, or the index of the first face with a vertex index outside
// [0, n_vertices) (the faces before it are drawn).
using DrawFacesFn = long (*)(const ProjectedVertex* verts, int n_vertices, const int* faces,
                             size_t n_faces, double back_sign, double depth_scale, float* depth,
                             int width, int height, int bounds[4], bool all_zero);

long DrawFacesPortable(const ProjectedVertex* verts, int n_vertices, const int* faces,
                       size_t n_faces, double back_sign, double depth_scale, float* depth,
                       int width, int height, int bounds[4], bool all_zero);
// Only call it when HasAvx2(); where the build has no AVX2 version it is the portable one.
long DrawFacesAvx2(const ProjectedVertex* verts, int n_vertices, const int* faces, size_t n_faces,
                   double back_sign, double depth_scale, float* depth, int width, int height,
                   int bounds[4], bool all_zero);
// Whether this build has the AVX2 version and this CPU runs it.
bool HasAvx2();
// The version DepthRenderer runs: the AVX2 one where HasAvx2(), unless the environment variable
// POSEBENCH_SIMD is "sse2" (read once); its name ("avx2", "sse2" or "scalar") in *name.
DrawFacesFn SelectedDrawFaces(const char** name = nullptr);

}  // namespace posebench::depth_render_kernels
