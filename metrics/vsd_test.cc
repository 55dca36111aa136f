#include "metrics/vsd.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace posebench {
namespace {

constexpr Intrinsics kK{500, 500, 3.5, 2.5};
constexpr int kW = 8, kH = 6;

DepthImageView View(const std::vector<float>& d) { return {d.data(), kW, kH}; }

TEST(Vsd, TausAreNumpyArange) {
  const std::vector<double> taus = Bop19VsdTaus();
  ASSERT_EQ(taus.size(), 10u);
  EXPECT_EQ(taus[0], 0.05);
  EXPECT_EQ(taus[1], 0.1);
  EXPECT_EQ(taus[2], 0.15000000000000002);  // np.arange(0.05, 0.51, 0.05)[2]
  EXPECT_EQ(taus[6], 0.35000000000000003);
  EXPECT_EQ(taus[9], 0.5);
  EXPECT_EQ(Bop19VsdDelta("ycbv"), 15.0);
  EXPECT_EQ(Bop19VsdDelta("itodd"), 5.0);
  EXPECT_FALSE(Bop19VsdDelta("ycb").has_value());
}

TEST(Vsd, EmptyRegionEqualsTheWholeImage) {
  // Without a region the bounds of the renders' non-zero pixels are found first: the errors of
  // every pixel read, on sparse renders (a -0.0f pixel among them), renders touching the image's
  // borders, and none at all.
  const PixelRect whole{0, 0, kW - 1, kH - 1};
  std::vector<float> test(kW * kH, 1000.0f);
  for (int i = 0; i < kW * kH; i += 3) test[i] = 990.0f + static_cast<float>(i % 7) * 5.0f;
  VsdParams params;
  params.diameter = 50;
  for (int c = 0; c < 4; ++c) {
    std::vector<float> est(kW * kH, 0.0f), gt(kW * kH, 0.0f);
    if (c == 0) {
      est[2 * kW + 3] = 1001.0f;
      gt[4 * kW + 6] = 1003.0f;
      est[1 * kW + 5] = -0.0f;
    } else if (c == 1) {
      est[0] = 995.0f;
      gt[kW * kH - 1] = 1010.0f;
      gt[kW - 1] = 1000.0f;
    } else if (c == 2) {
      for (int i = 0; i < kW * kH; i += 5) (i % 2 ? est : gt)[i] = 1000.0f + static_cast<float>(i);
    }
    const std::vector<double> full = VsdErrors(View(est), View(gt), View(test), kK, params, whole);
    EXPECT_EQ(VsdErrors(View(est), View(gt), View(test), kK, params), full) << c;
    if (c == 3) {
      EXPECT_EQ(full, std::vector<double>(10, 1.0));
    }
  }
}

TEST(Vsd, EmptyUnionIsOneAndEqualPosesZero) {
  std::vector<float> zero(kW * kH, 0.0f), model(kW * kH, 0.0f), test(kW * kH, 900.0f);
  for (int i = 10; i < 30; ++i) model[i] = 1000.0f;
  VsdParams params;
  params.diameter = 100;
  EXPECT_EQ(VsdErrors(View(zero), View(zero), View(test), kK, params),
            std::vector<double>(10, 1.0));
  // The model 100 mm behind the test surface: invisible in the GT pose and the estimate.
  EXPECT_EQ(VsdErrors(View(model), View(model), View(test), kK, params),
            std::vector<double>(10, 1.0));
  // In front of it (or where the test depth is missing): visible, equal poses give 0.
  std::vector<float> near_test(kW * kH, 1100.0f);
  EXPECT_EQ(VsdErrors(View(model), View(model), View(near_test), kK, params),
            std::vector<double>(10, 0.0));
  EXPECT_EQ(VsdErrors(View(model), View(model), View(zero), kK, params),
            std::vector<double>(10, 0.0));
}

// Hand-computed: the GT covers pixels 10..29 (20), the estimate 20..39 at a depth 8 mm further,
// the test depth equals the GT depth everywhere (the scene is the GT object in front of nothing).
TEST(Vsd, HandComputedMasksAndStepCost) {
  std::vector<float> gt(kW * kH, 0.0f), est(kW * kH, 0.0f), test(kW * kH, 0.0f);
  for (int i = 10; i < 30; ++i) gt[i] = test[i] = 1000.0f;
  for (int i = 20; i < 40; ++i) est[i] = 1008.0f;
  VsdParams params;
  params.diameter = 100;
  params.delta = 15;
  // visib_gt: 10..29 (20). visib_est: est - test <= 15 on 20..29, test == 0 on 30..39: 20..39.
  // Union 10..39 (30), intersection 20..29 (10), each with |dist_gt - dist_est| ~ 8 mm / 100,
  // so cost 1 for tau <= 0.08: taus 0.05 -> (10 + 20) / 30; 0.1 ... -> 20 / 30.
  const std::vector<double> e = VsdErrors(View(est), View(gt), View(test), kK, params);
  ASSERT_EQ(e.size(), 10u);
  EXPECT_EQ(e[0], 30.0 / 30.0);
  for (size_t i = 1; i < e.size(); ++i) EXPECT_EQ(e[i], 20.0 / 30.0) << i;
  // Estimate 20 mm behind the test surface: not visible by itself where the test depth is
  // valid, but visible there through visib_gt (estimate_visib_mask_est's second term).
  for (int i = 20; i < 40; ++i) est[i] = 1020.0f;
  const std::vector<double> e2 = VsdErrors(View(est), View(gt), View(test), kK, params);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(e2[i], 1.0) << i;  // 0.2 > tau
  for (size_t i = 4; i < e2.size(); ++i) EXPECT_EQ(e2[i], 20.0 / 30.0) << i;
  // The region argument changes nothing when it holds both renders.
  EXPECT_EQ(VsdErrors(View(est), View(gt), View(test), kK, params, PixelRect{0, 1, 7, 4}), e2);
}

// pose_error.vsd's step cost written out (a division per pixel, one pass per tau), the reference
// for VsdErrors' histogram of thresholds.
std::vector<double> VsdByDivision(const std::vector<float>& est, const std::vector<float>& gt,
                                  const std::vector<float>& test, const VsdParams& p) {
  const auto dist = [](int x, int y, float depth) {
    const double d = depth, a = (x - kK.cx) / kK.fx * d, b = (y - kK.cy) / kK.fy * d;
    return std::sqrt(a * a + b * b + d * d);
  };
  const auto visible = [&](double model, double t) {
    return (static_cast<float>(model) - static_cast<float>(t) <= static_cast<float>(p.delta) ||
            t == 0) &&
           model > 0;
  };
  std::vector<double> inter;
  int64_t union_count = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const size_t i = static_cast<size_t>(y * kW + x);
      const double de = dist(x, y, est[i]), dg = dist(x, y, gt[i]), dt = dist(x, y, test[i]);
      const bool vg = visible(dg, dt), ve = visible(de, dt) || (vg && de > 0);
      union_count += vg || ve;
      if (vg && ve)
        inter.push_back(std::abs(dg - de) / (p.normalized_by_diameter ? p.diameter : 1));
    }
  }
  std::vector<double> e;
  for (const double tau : p.taus) {
    if (union_count == 0) {
      e.push_back(1.0);
      continue;
    }
    int64_t costs = 0;
    for (const double v : inter) costs += v >= tau;
    e.push_back(static_cast<double>(costs + union_count - static_cast<int64_t>(inter.size())) /
                static_cast<double>(union_count));
  }
  return e;
}

TEST(Vsd, CostsCountTheErrorsThatReachEachTauAsTheDivisionDoes) {
  // VsdErrors counts an error against a threshold found once per tau instead of dividing it by
  // the diameter: the same counts, here at taus equal to the quotients of the pixels themselves
  // (the boundaries) and one float step either side, at unsorted, repeated, negative, infinite
  // and NaN taus, and at diameters that are tiny, huge, zero, negative, infinite or NaN.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<float> est(kW * kH), gt(kW * kH), test(kW * kH);
    for (size_t i = 0; i < est.size(); ++i) {
      est[i] = unit(rng) < 0.15 ? 0.0f : static_cast<float>(900 + 200 * unit(rng));
      gt[i] = unit(rng) < 0.15 ? 0.0f : static_cast<float>(900 + 200 * unit(rng));
      test[i] = unit(rng) < 0.1 ? 0.0f : static_cast<float>(880 + 200 * unit(rng));
    }
    VsdParams p;
    p.delta = 15 + 60 * unit(rng);
    const double diameters[] = {1e-300, 1e-3, 0.7,   63.0,     211.3,
                                1e300,  0.0,  -50.0, HUGE_VAL, std::nan("")};
    p.diameter = trial < 50 ? std::pow(10.0, -1 + 4 * unit(rng)) : diameters[trial - 50];
    p.normalized_by_diameter = trial % 7 != 3;
    // The quotients of the pixels (the reference's own), each as a tau and a step either side.
    const double d = p.normalized_by_diameter ? p.diameter : 1.0;
    std::vector<double> quotients;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const auto dist = [&](float depth) {
          const double z = depth, a = (x - kK.cx) / kK.fx * z, b = (y - kK.cy) / kK.fy * z;
          return std::sqrt(a * a + b * b + z * z);
        };
        const size_t i = static_cast<size_t>(y * kW + x);
        quotients.push_back(std::abs(dist(gt[i]) - dist(est[i])) / d);
      }
    }
    p.taus = {0.3, 0.05, 0.05, 0.0, -1.0, HUGE_VAL, -HUGE_VAL, std::nan("")};
    for (int k = 0; k < 12; ++k) {
      const double q = quotients[rng() % quotients.size()];
      p.taus.insert(p.taus.end(), {q, std::nextafter(q, HUGE_VAL), std::nextafter(q, -HUGE_VAL)});
    }
    EXPECT_EQ(VsdErrors(View(est), View(gt), View(test), kK, p, PixelRect{0, 0, kW - 1, kH - 1}),
              VsdByDivision(est, gt, test, p))
        << "trial " << trial << " diameter " << p.diameter;
  }
}

TEST(Vsd, VisibleMaskBop19) {
  std::vector<float> model(kW * kH, 0.0f), test(kW * kH, 0.0f);
  model[1] = model[2] = model[3] = model[4] = 1000.0f;
  test[1] = 1010.0f;  // behind the model: visible
  test[2] = 980.0f;   // 20 mm in front: hidden (delta 15)
  test[3] = 0.0f;     // no depth: visible (bop19)
  test[4] = 986.0f;   // 14 mm in front (to float rounding of the distances): within delta
  test[5] = 500.0f;   // no model
  const std::vector<uint8_t> mask = VisibleMaskBop19(View(model), View(test), kK, 15);
  EXPECT_EQ(std::vector<uint8_t>(mask.begin(), mask.begin() + 7),
            (std::vector<uint8_t>{0, 1, 0, 1, 1, 0, 0}));
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1), 3);
}

TEST(Vsd, OverlappingSphereProjections) {
  EXPECT_TRUE(OverlappingSphereProjections(50, {0, 0, 1000}, {90, 0, 1000}));
  EXPECT_FALSE(OverlappingSphereProjections(50, {0, 0, 1000}, {101, 0, 1000}));
  EXPECT_FALSE(OverlappingSphereProjections(50, {0, 0, 0}, {0, 0, 1000}));
}

// A square 10 cm wide in the model's z = 0 plane (two triangles), seen at 640 x 480 with an
// empty test image; the VSD parameters with its diameter.
struct SquareScene {
  std::vector<Eigen::Vector3d> v = {
      {-0.05, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0}, {-0.05, 0.05, 0}};
  std::vector<Eigen::Vector3i> f = {{0, 1, 2}, {0, 2, 3}};
  Intrinsics k{500, 500, 320, 240};
  std::vector<float> test = std::vector<float>(640 * 480, 0.0f);
  VsdParams params = [] {
    VsdParams p;
    p.diameter = std::sqrt(2.0) * 100;
    return p;
  }();
  DepthImageView view() const { return {test.data(), 640, 480}; }
};

TEST(Vsd, CalculatorRendersBothPoses) {
  // The square at 1 m, the estimate shifted by 2 cm in x.
  const SquareScene s;
  Rigid3 gt, est, far;
  gt.translation = {0, 0, 1};
  est.translation = {0.02, 0, 1};
  far.translation = {0.5, 0, 1};
  VsdCalculator calc;
  EXPECT_EQ(calc.Errors(s.v, s.f, gt, gt, s.view(), s.k, s.params), std::vector<double>(10, 0.0));
  const std::vector<double> e = calc.Errors(s.v, s.f, est, gt, s.view(), s.k, s.params);
  // 50 x 50 pixels each, overlapping in 40 x 50: (2500 + 2500 - 2 * 2000) / 3000 = 1/3.
  EXPECT_NEAR(e[0], 1.0 / 3.0, 1e-12);
  EXPECT_EQ(calc.Errors(s.v, s.f, far, gt, s.view(), s.k, s.params),
            std::vector<double>(10, 1.0));  // sphere projections apart: not rendered
}

TEST(Vsd, CalculatorReusesRendersOfTheSamePose) {
  // Two estimates of one ground truth, then an estimate against two ground truths: the reused
  // renders give the errors of a fresh calculator, and a changed mesh after Forget() is drawn.
  SquareScene s;
  std::vector<Eigen::Vector3d>& v = s.v;
  const std::vector<Eigen::Vector3i>& f = s.f;
  const Intrinsics& k = s.k;
  const VsdParams& params = s.params;
  const DepthImageView view = s.view();
  Rigid3 gt, gt2, est, est2;
  gt.translation = {0, 0, 1};
  gt2.translation = {-0.01, 0.01, 1};
  est.translation = {0.02, 0, 1};
  est2.translation = {0, 0.03, 1.01};
  const auto fresh = [&](const Rigid3& e, const Rigid3& g) {
    VsdCalculator c;
    return c.Errors(v, f, e, g, view, k, params);
  };
  VsdCalculator calc;
  EXPECT_EQ(calc.Errors(v, f, est, gt, view, k, params), fresh(est, gt));
  EXPECT_EQ(calc.Errors(v, f, est2, gt, view, k, params), fresh(est2, gt));
  EXPECT_EQ(calc.renders_drawn(), 3);
  EXPECT_EQ(calc.renders_reused(), 1);  // the ground truth's
  EXPECT_EQ(calc.Errors(v, f, est2, gt2, view, k, params), fresh(est2, gt2));
  EXPECT_EQ(calc.renders_reused(), 2);  // the estimate's
  EXPECT_NE(fresh(est2, gt2), fresh(est2, gt));
  // Other intrinsics: both drawn again.
  const Intrinsics k2{520, 500, 320, 240};
  VsdCalculator c2;
  const std::vector<double> before = c2.Errors(v, f, est2, gt2, view, k2, params);
  EXPECT_EQ(calc.Errors(v, f, est2, gt2, view, k2, params), before);
  EXPECT_EQ(calc.renders_drawn(), 6);
  // The mesh changed in place (the same vectors): without Forget() the renders are reused (the
  // documented contract), after it they are drawn.
  for (Eigen::Vector3d& p : v) p *= 0.5;
  VsdCalculator c3;
  const std::vector<double> halved = c3.Errors(v, f, est2, gt2, view, k2, params);
  EXPECT_NE(halved, before);
  EXPECT_EQ(c2.Errors(v, f, est2, gt2, view, k2, params), before);
  calc.Forget();
  EXPECT_EQ(calc.Errors(v, f, est2, gt2, view, k2, params), halved);
  EXPECT_EQ(calc.renders_drawn(), 8);
}

TEST(Vsd, CalculatorSkippingBackFacesGivesTheSameErrors) {
  // A closed cube 10 cm wide at 1 m, turned; the estimate turned and shifted further.
  const double h = 0.05;
  const std::vector<Eigen::Vector3d> v = {{-h, -h, -h}, {h, -h, -h}, {h, h, -h}, {-h, h, -h},
                                          {-h, -h, h},  {h, -h, h},  {h, h, h},  {-h, h, h}};
  const std::vector<Eigen::Vector3i> f = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                          {0, 1, 5}, {0, 5, 4}, {3, 7, 6}, {3, 6, 2},
                                          {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  const int o = ClosedSurfaceOrientation(v, f);
  ASSERT_NE(o, 0);
  Rigid3 gt, est;
  gt.rotation = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  gt.translation = {0, 0, 1};
  est.rotation = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  est.translation = {0.02, -0.01, 1.03};
  const Intrinsics k{500, 500, 320, 240};
  std::vector<float> test(640 * 480, 0.0f);
  for (size_t i = 0; i < test.size(); i += 2) test[i] = 1000.0f;
  VsdParams params;
  params.diameter = std::sqrt(3.0) * 100;
  const DepthImageView view{test.data(), 640, 480};
  VsdCalculator all, culled, wrong;
  const std::vector<double> e = all.Errors(v, f, est, gt, view, k, params);
  EXPECT_GT(e[0], 0.0);
  EXPECT_LT(e[9], 1.0);
  EXPECT_EQ(culled.Errors(v, f, est, gt, view, k, params, o), e);
  EXPECT_EQ(culled.est_renderer()->depth(), all.est_renderer()->depth());
  EXPECT_EQ(culled.gt_renderer()->depth(), all.gt_renderer()->depth());
  // Told the opposite orientation, the renders keep the far faces: other images.
  wrong.Errors(v, f, est, gt, view, k, params, -o);
  EXPECT_NE(wrong.gt_renderer()->depth(), all.gt_renderer()->depth());
}

}  // namespace
}  // namespace posebench
