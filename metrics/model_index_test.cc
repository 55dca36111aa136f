#include "metrics/model_index.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/object_classes.h"
#include "core/test_data.h"
#include "loaders/point_set.h"

namespace posebench {
namespace {

Rigid3 RandomPose(std::mt19937_64& rng, double angle_max_rad, double translation_max_m) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
  axis.normalize();
  const double angle = angle_max_rad * (0.5 * (unit(rng) + 1.0));
  Rigid3 pose;
  pose.rotation = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  pose.translation = translation_max_m * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  return pose;
}

TEST(ModelIndex, NearestEqualsBruteForceOnRandomCloud) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::vector<Eigen::Vector3d> points(500);
  for (auto& p : points) p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  const auto index = ModelIndex::Create(points);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x(normal(rng), normal(rng), normal(rng));
    double best = 1e300;
    for (const auto& q : points) best = std::min(best, (x - q).squaredNorm());
    EXPECT_NEAR(index->Nearest(x).second, best, 1e-15);
  }
}

TEST(ModelIndex, IdentityGivesZero) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const auto index = ModelIndex::Create(points);
  EXPECT_EQ(index->MeanNearestDistance(Rigid3::Identity()), 0.0);
}

TEST(ModelIndex, LeafSizeOptionIsChecked) {
  std::string error;
  EXPECT_TRUE(ModelIndexOptions{}.Check(&error));
  EXPECT_FALSE(ModelIndexOptions{.leaf_size = 0}.Check(&error));
  EXPECT_NE(error.find("leaf_size = 0"), std::string::npos);
}

// The acceptance test: KD-tree ADD-S equals brute force (relative 1e-12) on the 21 real
// models, near ground truth and for random poses, for several leaf sizes.
TEST(ModelIndex, EqualsBruteForceOnRealModels) {
  const auto dir = RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937_64 rng(2022);
  for (std::string_view name : kYcbvClassNames) {
    const auto points = ReadPointsXyz(*dir + "/models/" + std::string(name) + "/points.xyz");
    ASSERT_GE(points.size(), 2620u);
    for (int leaf_size : {1, 8, 32}) {
      const auto index = ModelIndex::Create(points, {.leaf_size = leaf_size});
      for (int trial = 0; trial < 4; ++trial) {
        const bool near_gt = trial < 2;
        const Rigid3 pose =
            near_gt ? RandomPose(rng, 5.0 * M_PI / 180.0, 0.01) : RandomPose(rng, M_PI, 0.05);
        const double tree = index->MeanNearestDistance(pose);
        const double brute = MeanNearestDistanceBruteForce(points, pose);
        EXPECT_NEAR(tree, brute, 1e-12 * brute)
            << name << " leaf " << leaf_size << " trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace posebench
