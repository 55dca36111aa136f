#include "metrics/diameter.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/object_classes.h"
#include "loaders/models/point_set.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

TEST(ModelDiameter, EqualsBruteForceOnRandomClouds) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> points(static_cast<size_t>(50 + 37 * trial));
    for (Eigen::Vector3d& p : points) p = {g(rng), 0.3 * g(rng), 2.0 * g(rng)};
    EXPECT_EQ(ModelDiameter(points), ModelDiameterBruteForce(points)) << "trial " << trial;
  }
}

TEST(ModelDiameter, KnownShapes) {
  // A box 0.1 x 0.2 x 0.3: the diameter is the space diagonal.
  std::vector<Eigen::Vector3d> box;
  for (int i = 0; i < 8; ++i) box.emplace_back(0.1 * (i & 1), 0.2 * ((i >> 1) & 1), 0.3 * (i >> 2));
  EXPECT_NEAR(ModelDiameter(box), std::sqrt(0.01 + 0.04 + 0.09), 1e-15);
  EXPECT_EQ(ModelDiameter(std::vector<Eigen::Vector3d>{{1, 2, 3}}), 0.0);
  EXPECT_EQ(ModelDiameter(std::vector<Eigen::Vector3d>{}), 0.0);
}

TEST(ModelDiameter, EqualsBruteForceOnRealModels) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  for (std::string_view name : kYcbvClassNames) {
    const auto points = ReadPointsXyz(*dir + "/models/" + std::string(name) + "/points.xyz");
    const double d = ModelDiameter(points);
    EXPECT_EQ(d, ModelDiameterBruteForce(points)) << name;
    EXPECT_GT(d, 0.05) << name;  // YCB objects are 5 to 50 cm across
    EXPECT_LT(d, 0.6) << name;
  }
}

}  // namespace
}  // namespace posebench
