// The two versions of VsdErrors' pixel pass (metrics/vsd_kernels.h) give the same counts, on
// random renders with empty pixels, -0.0f, NaN and infinite depths, on regions of every width
// (the AVX2 version's last one to three pixels of a row go to the portable one), with and
// without the division.
#include "metrics/vsd_kernels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "metrics/depth_render_kernels.h"

namespace posebench::vsd_kernels {
namespace {

TEST(VsdKernels, VersionsCountTheSame) {
  if (!depth_render_kernels::HasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: one version only";
  const int w = 37, h = 23;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = HUGE_VALF;
  const auto depth = [&](double p_empty) {
    const double u = unit(rng);
    if (u < p_empty) return u < p_empty / 2 ? 0.0f : -0.0f;
    if (u > 0.995) return u > 0.998 ? nan : inf;
    return static_cast<float>(800 + 400 * unit(rng));
  };
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<float> est(w * h), gt(w * h), test(w * h);
    for (int i = 0; i < w * h; ++i) {
      est[i] = depth(0.3), gt[i] = depth(0.3), test[i] = depth(0.1);
    }
    std::vector<double> pre_x(w);
    for (int x = 0; x < w; ++x) pre_x[x] = (x - 17.3) / 600.0;
    std::vector<double> thresholds;
    for (double t = 0.0; t < 300; t += 10 + 40 * unit(rng)) thresholds.push_back(t / 211.0);
    PixelPass p;
    p.est = est.data(), p.gt = gt.data(), p.test = test.data(), p.width = w;
    p.x1 = static_cast<int>(rng() % 8), p.x2 = p.x1 + static_cast<int>(rng() % (w - p.x1));
    p.y1 = static_cast<int>(rng() % 5), p.y2 = h - 1 - static_cast<int>(rng() % 5);
    p.pre_x = pre_x.data(), p.cy = 11.7, p.fy = 610.0;
    p.delta = static_cast<float>(5 + 30 * unit(rng));
    p.thresholds = thresholds.data(), p.n_thresholds = thresholds.size();
    p.divide = trial % 2 == 0, p.diameter = 211.0;
    if (!p.divide) {
      for (double& t : thresholds) t *= 211.0;
    }
    // Thresholds equal to errors of pixels (the comparison's boundary).
    for (int k = 0; k < 6; ++k) {
      const int x = p.x1 + static_cast<int>(rng() % (p.x2 - p.x1 + 1)), y = p.y1 + 3;
      const double pre_y = (y - p.cy) / p.fy;
      const size_t i = static_cast<size_t>(y * w + x);
      const double e = std::abs(DepthToDistance(pre_x[x], pre_y, gt[i]) -
                                DepthToDistance(pre_x[x], pre_y, est[i]));
      if (std::isfinite(e)) thresholds.push_back(p.divide ? e / p.diameter : e);
    }
    std::sort(thresholds.begin(), thresholds.end());
    p.thresholds = thresholds.data(), p.n_thresholds = thresholds.size();
    std::vector<int64_t> hist_a(thresholds.size() + 3, 0), hist_b = hist_a;
    int64_t union_a = 0, union_b = 0;
    PixelPassPortable(p, hist_a.data(), &union_a);
    PixelPassAvx2(p, hist_b.data(), &union_b);
    EXPECT_EQ(union_a, union_b) << "trial " << trial;
    hist_a.back() = hist_b.back() = 0;  // scratch
    EXPECT_EQ(hist_a, hist_b) << "trial " << trial;
    EXPECT_GT(union_a, 0);
  }
}

}  // namespace
}  // namespace posebench::vsd_kernels
