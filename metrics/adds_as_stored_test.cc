// ADD-S with the estimate's rotation as stored (ModelIndex::MeanNearestDistance(gt, est)): equal
// to the plain camera-frame brute force (relative 1e-12) for rotations 1e-7 ... 1e-4 off
// orthonormal, on real models; bit-identical to the model-frame path for orthonormal ones.
// Named ModelIndex.* so metrics_test_simd_sse2 runs them with the portable kernels as well.
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "loaders/models/point_set.h"
#include "metrics/model_index.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

constexpr const char* kModels[] = {"002_master_chef_can", "011_banana", "024_bowl", "037_scissors",
                                   "061_foam_brick"};

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng, double angle_max_rad) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  return Eigen::AngleAxisd(angle_max_rad * 0.5 * (unit(rng) + 1.0), axis).toRotationMatrix();
}

double OffOrthonormal(const Eigen::Matrix3d& r) {
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

// R (I + A) with A random, scaled so that the max abs entry of R^T R - I is about `off`.
Eigen::Matrix3d NonOrthonormal(std::mt19937_64& rng, const Eigen::Matrix3d& r, double off) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix3d a;
  for (Eigen::Index i = 0; i < 9; ++i) a(i / 3, i % 3) = unit(rng);
  Eigen::Matrix3d m = r * (Eigen::Matrix3d::Identity() + a);
  for (int i = 0; i < 3; ++i) {  // the offset is not linear in the scale: iterate
    a *= off / OffOrthonormal(m);
    m = r * (Eigen::Matrix3d::Identity() + a);
  }
  return m;
}

struct Case {
  Rigid3 gt;
  Rigid3 est;
};

Case MakeCase(std::mt19937_64& rng, bool near_gt, double off) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Case c;
  c.gt.rotation = RandomRotation(rng, M_PI);
  c.gt.translation = Eigen::Vector3d(0.1 * unit(rng), 0.1 * unit(rng), 0.9 + 0.2 * unit(rng));
  const Eigen::Matrix3d r_est =
      (near_gt ? RandomRotation(rng, 5.0 * M_PI / 180.0) : RandomRotation(rng, M_PI)) *
      c.gt.rotation;
  c.est.rotation = off > 0 ? NonOrthonormal(rng, r_est, off) : r_est;
  c.est.translation =
      c.gt.translation + (near_gt ? 0.01 : 0.05) * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  return c;
}

TEST(ModelIndex, AddsAsStoredEqualsCameraFrameBruteForce) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937_64 rng(913);
  double old_path_gap = 0.0;  // relative, of the model-frame path with R_e^T as R_e^-1
  for (const char* name : kModels) {
    const auto points = ReadPointsXyz(*dir + "/models/" + name + "/points.xyz");
    const std::vector<int> leaf_sizes = {1, 7, 64};
    std::vector<std::unique_ptr<ModelIndex>> indexes;
    for (int leaf_size : leaf_sizes) {
      indexes.push_back(ModelIndex::Create(points, {.leaf_size = leaf_size}));
    }
    for (double off : {1e-7, 1e-6, 1e-5, 1e-4}) {
      for (bool near_gt : {true, false}) {
        const Case c = MakeCase(rng, near_gt, off);
        ASSERT_GT(OffOrthonormal(c.est.rotation), 0.5 * off);
        // One brute force per case (the test's cost), against every leaf size's tree.
        const double brute = MeanNearestDistanceCameraBruteForce(points, c.gt, c.est);
        for (size_t k = 0; k < indexes.size(); ++k) {
          const auto& index = indexes[k];
          const int leaf_size = leaf_sizes[k];
          const double tree = index->MeanNearestDistance(c.gt, c.est);
          EXPECT_NEAR(tree, brute, 1e-12 * brute)
              << name << " leaf " << leaf_size << " off " << off << " near " << near_gt;
          const double old_path = index->MeanNearestDistance(c.est.Inverse() * c.gt);
          old_path_gap = std::max(old_path_gap, std::abs(old_path - brute) / brute);
        }
      }
    }
  }
  // The test can fail: the model-frame path alone is measurably off for these rotations.
  EXPECT_GT(old_path_gap, 1e-9);
  RecordProperty("old_path_gap_relative", std::to_string(old_path_gap));
}

TEST(ModelIndex, AddsAsStoredIsTheModelFramePathForOrthonormalRotations) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937_64 rng(14);
  for (const char* name : kModels) {
    const auto points = ReadPointsXyz(*dir + "/models/" + std::string(name) + "/points.xyz");
    const auto index = ModelIndex::Create(points);
    for (int trial = 0; trial < 6; ++trial) {
      Case c = MakeCase(rng, trial % 2 == 0, 0.0);
      if (trial >= 4) {  // a quaternion estimate, as the loaders make them
        const Eigen::Quaterniond q(c.est.rotation);
        c.est.rotation = q.normalized().toRotationMatrix();
      }
      ASSERT_LE(OffOrthonormal(c.est.rotation), kOrthonormalAtRounding);
      EXPECT_EQ(index->MeanNearestDistance(c.gt, c.est),
                index->MeanNearestDistance(c.est.Inverse() * c.gt))
          << name << " trial " << trial;
    }
  }
}

// A matrix far from a rotation or singular (the loaders reject both): the function stays exact
// (it takes the brute force).
TEST(ModelIndex, AddsAsStoredIsExactForAnyMatrix) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::vector<Eigen::Vector3d> points(300);
  for (Eigen::Vector3d& p : points) p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  const auto index = ModelIndex::Create(points, {.leaf_size = 4});
  Case c = MakeCase(rng, true, 0.0);
  for (double s : {0.5, 2.0}) {
    Case scaled = c;
    scaled.est.rotation *= s;
    const double brute = MeanNearestDistanceCameraBruteForce(points, scaled.gt, scaled.est);
    EXPECT_NEAR(index->MeanNearestDistance(scaled.gt, scaled.est), brute, 1e-12 * brute) << s;
  }
  c.est.rotation.col(2).setZero();  // singular
  const double brute = MeanNearestDistanceCameraBruteForce(points, c.gt, c.est);
  EXPECT_NEAR(index->MeanNearestDistance(c.gt, c.est), brute, 1e-12 * brute);
}

}  // namespace
}  // namespace posebench
