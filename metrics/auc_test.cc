#include "metrics/auc.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace posebench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Auc, ThousandAtOneCentimetre) {
  const std::vector<double> d(1000, 0.01);
  EXPECT_NEAR(100.0 * VocapAuc(d), 100.0 * (1.0 - 0.1 * 999.0 / 1000.0), 1e-12);
  EXPECT_NEAR(100.0 * ClosedFormAuc(d), 100.0 * (1.0 - 0.1 * 999.0 / 1000.0), 1e-12);
}

TEST(Auc, EmptyAndAllInfiniteAreZero) {
  EXPECT_EQ(VocapAuc({}), 0.0);
  EXPECT_EQ(ClosedFormAuc({}), 0.0);
  const std::vector<double> inf(5, kInf);
  EXPECT_EQ(VocapAuc(inf), 0.0);
  EXPECT_EQ(ClosedFormAuc(inf), 0.0);
  const std::vector<double> above = {0.2, 0.10000001};
  EXPECT_EQ(VocapAuc(above), 0.0);
}

TEST(Auc, ExactlyMaxStaysFinite) {
  // D(D > 0.1) = inf is strict: 0.1 is a success. mrec = [0 0.1 0.1], mpre = [0 .5 .5]:
  // area 0.1 * 0.5, times 10.
  const std::vector<double> d = {0.1, kInf};
  EXPECT_DOUBLE_EQ(VocapAuc(d), 0.5);
  EXPECT_DOUBLE_EQ(ClosedFormAuc(d), 0.5);
  const std::vector<double> above = {std::nextafter(0.1, 1.0), kInf};
  EXPECT_EQ(VocapAuc(above), 0.0);
  const std::vector<double> e = {0.0, 0.1};
  // mrec = [0 0 0.1 0.1], mpre = [0 .5 1 1]: area 0.1 * 1, times 10; closed form (2 - 10*0)/2.
  EXPECT_DOUBLE_EQ(VocapAuc(e), 1.0);
  EXPECT_DOUBLE_EQ(ClosedFormAuc(e), 1.0);
}

TEST(Auc, NanCountsAsFailure) {
  const std::vector<double> d = {0.05, std::nan("")};
  const std::vector<double> e = {0.05, kInf};
  EXPECT_EQ(VocapAuc(d), VocapAuc(e));
}

TEST(Auc, HandComputedSmallCase) {
  // d = [0.02, 0.04, inf, inf]: (m - 10 * 0.02) / n = (2 - 0.2) / 4.
  const std::vector<double> d = {0.04, kInf, 0.02, kInf};
  EXPECT_NEAR(VocapAuc(d), 0.45, 1e-15);
}

TEST(Auc, ProcedureAndClosedFormAgreeOnRandomInputsWithTies) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 0.15);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 97;
    std::vector<double> d(static_cast<size_t>(n));
    for (double& v : d) {
      const double r = u(rng);
      // Quantised values make ties; some exactly 0.1, some 0, some failures.
      if (r < 0.01)
        v = kInf;
      else if (r < 0.02)
        v = 0.1;
      else if (r < 0.025)
        v = 0.0;
      else
        v = std::round(r * 200.0) / 200.0;
    }
    EXPECT_NEAR(VocapAuc(d), ClosedFormAuc(d), 1e-12) << "trial " << trial;
    EXPECT_NEAR(VocapAuc(d, 0.05), ClosedFormAuc(d, 0.05), 1e-12) << "trial " << trial;
  }
}

TEST(Auc, AccuracyBelowIsStrictAndCountsFailures) {
  const std::vector<double> d = {0.01, 0.02, 0.019, kInf};
  EXPECT_DOUBLE_EQ(AccuracyBelow(d, 0.02), 0.5);
}

TEST(Auc, AccuracyAtThresholds) {
  const std::vector<double> d = {0.01, 0.02, 0.03, kInf};
  const std::vector<double> t = {0.0, 0.02, 0.1};
  const std::vector<double> a = AccuracyAtThresholds(d, t);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  EXPECT_DOUBLE_EQ(a[1], 0.5);
  EXPECT_DOUBLE_EQ(a[2], 0.75);
  EXPECT_EQ(LinearThresholds(0.1, 11)[10], 0.1);
}

TEST(Auc, ExactAreaCountsTheLargestFiniteDistance) {
  // One instance at 4.6 cm: the toolbox never counts the largest finite error (AUC 100); the
  // exact area is (0.1 - 0.046) / 0.1.
  const std::vector<double> one = {0.046};
  EXPECT_DOUBLE_EQ(100.0 * VocapAuc(one), 100.0);
  EXPECT_NEAR(100.0 * ExactAreaAuc(one), 54.0, 1e-12);
  const std::vector<double> mixed = {0.01, 0.03, kInf, 0.2, std::nan("")};
  EXPECT_NEAR(ExactAreaAuc(mixed), ((0.1 - 0.01) + (0.1 - 0.03)) / (0.1 * 5.0), 1e-15);
  EXPECT_EQ(ExactAreaAuc({}), 0.0);
  EXPECT_EQ(Auc(one, 0.1, AucKind::kToolbox), VocapAuc(one));
  EXPECT_EQ(Auc(one, 0.1, AucKind::kExactArea), ExactAreaAuc(one));
}

TEST(Auc, ExactAreaEqualsTheIntegralOfTheCurve) {
  // Riemann sum of AccuracyAtThresholds over a fine grid converges to the exact area.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.15);
  std::vector<double> d(200);
  for (double& v : d) v = u(rng);
  const std::vector<double> t = LinearThresholds(0.1, 200001);
  const std::vector<double> acc = AccuracyAtThresholds(d, t);
  double area = 0.0;
  for (size_t i = 1; i < t.size(); ++i) area += (t[i] - t[i - 1]) * 0.5 * (acc[i] + acc[i - 1]);
  EXPECT_NEAR(ExactAreaAuc(d), area / 0.1, 1e-4);
}

TEST(Auc, KindNames) {
  EXPECT_EQ(ParseAucKind("toolbox"), AucKind::kToolbox);
  EXPECT_EQ(ParseAucKind("exact-area"), AucKind::kExactArea);
  EXPECT_FALSE(ParseAucKind("exact"));
  EXPECT_STREQ(AucKindName(AucKind::kExactArea), "exact-area");
  EXPECT_STREQ(AucKindLabel(AucKind::kToolbox), "AUC (toolbox VOCap)");
}

}  // namespace
}  // namespace posebench
