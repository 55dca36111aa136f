#include "metrics/vsd_kernels.h"

#include <cmath>
#include <cstring>

#include "metrics/depth_render_kernels.h"

namespace posebench::vsd_kernels {

double DepthToDistance(double pre_x, double pre_y, float depth) {
  const double d = depth;
  const double a = pre_x * d, b = pre_y * d;
  return std::sqrt(a * a + b * b + d * d);
}

bool VisibleBop19(double dist_model, double dist_test, float delta) {
  return (static_cast<float>(dist_model) - static_cast<float>(dist_test) <= delta ||
          dist_test == 0) &&
         dist_model > 0;
}

void PixelPassPortable(const PixelPass& p, int64_t* hist, int64_t* union_count) {
  const size_t nth = p.n_thresholds;
  int64_t union_n = 0;
  for (int y = p.y1; y <= p.y2; ++y) {
    const double pre_y = (y - p.cy) / p.fy;
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(p.width);
    for (int x = p.x1; x <= p.x2; ++x) {
      const float de = p.est[row + x], dg = p.gt[row + x];
      if (de == 0.0f && dg == 0.0f) continue;  // both distances 0: in neither mask
      const double dist_test = DepthToDistance(p.pre_x[x], pre_y, p.test[row + x]);
      const double dist_gt = DepthToDistance(p.pre_x[x], pre_y, dg);
      const double dist_est = DepthToDistance(p.pre_x[x], pre_y, de);
      const bool visib_gt = VisibleBop19(dist_gt, dist_test, p.delta);
      const bool visib_est =
          VisibleBop19(dist_est, dist_test, p.delta) || (visib_gt && dist_est > 0);
      union_n += visib_gt || visib_est;
      double e = std::abs(dist_gt - dist_est);
      if (p.divide) e /= p.diameter;
      size_t j = 0;
      for (size_t k = 0; k < nth; ++k) j += e >= p.thresholds[k];
      ++hist[visib_gt && visib_est ? j : nth + 1];
    }
  }
  *union_count += union_n;
}

#if !defined(POSEBENCH_HAVE_AVX2_KERNELS)
void PixelPassAvx2(const PixelPass& p, int64_t* hist, int64_t* union_count) {
  PixelPassPortable(p, hist, union_count);
}
#endif

PixelPassFn SelectedPixelPass(const char** name) {
  const char* chosen = nullptr;
  depth_render_kernels::SelectedDrawFaces(&chosen);  // the renderer's choice (POSEBENCH_SIMD)
  if (name != nullptr) *name = chosen;
  return std::strcmp(chosen, "avx2") == 0 ? &PixelPassAvx2 : &PixelPassPortable;
}

}  // namespace posebench::vsd_kernels
