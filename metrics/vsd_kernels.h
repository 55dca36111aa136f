// Internal to metrics/vsd.cc: VsdErrors' pass over the pixels of its region, in a portable
// version and an AVX2 version (four pixels at a time), chosen at run time as DepthRenderer's face
// loop is (metrics/depth_render_kernels.h: POSEBENCH_SIMD=sse2 forces the portable one). Every
// pixel gets the same IEEE operations in both (no fused multiply-add), so the counts are equal
// (vsd_test.cc runs under both).
#pragma once

#include <cstddef>
#include <cstdint>

namespace posebench::vsd_kernels {

// misc.depth_im_to_dist_im_fast at one pixel: pre_x = (x - cx) / fx, pre_y = (y - cy) / fy;
// a zero depth has distance 0, exactly.
double DepthToDistance(double pre_x, double pre_y, float depth);
// visibility._estimate_visib_mask, visib_mode "bop19", at one pixel of distances: the
// difference in float32, as bop_toolkit computes it.
bool VisibleBop19(double dist_model, double dist_test, float delta);

// The pass's inputs: three row-major float images of `width` columns (the renders at the
// estimated and the ground-truth pose, the test depth), the inclusive region x1..x2, y1..y2,
// pre_x[x] = (x - cx) / fx for the region's columns, cy and fy, delta (float, as bop_toolkit
// compares), the error thresholds ascending (VsdErrors: the taus, or the raw thresholds that
// stand for them), and whether to divide each error by `diameter` first.
struct PixelPass {
  const float* est = nullptr;
  const float* gt = nullptr;
  const float* test = nullptr;
  int width = 0;
  int x1 = 0, y1 = 0, x2 = -1, y2 = -1;
  const double* pre_x = nullptr;
  double cy = 0, fy = 1;
  float delta = 0;
  const double* thresholds = nullptr;
  size_t n_thresholds = 0;
  bool divide = false;
  double diameter = 1;
};

// Counts, over the pixels where a render is non-zero, the union of the visibility masks into
// *union_count and each intersection pixel into hist[j], j the number of thresholds its error
// reaches; hist[n_thresholds + 1] receives the others of the union, hist[n_thresholds + 2] is
// scratch (hist holds n_thresholds + 3 counts).
using PixelPassFn = void (*)(const PixelPass& p, int64_t* hist, int64_t* union_count);

void PixelPassPortable(const PixelPass& p, int64_t* hist, int64_t* union_count);
// Only call it when depth_render_kernels::HasAvx2(); where the build has no AVX2 version it is
// the portable one.
void PixelPassAvx2(const PixelPass& p, int64_t* hist, int64_t* union_count);
// The version VsdErrors runs (as depth_render_kernels::SelectedDrawFaces chooses), its name in
// *name.
PixelPassFn SelectedPixelPass(const char** name = nullptr);

}  // namespace posebench::vsd_kernels
