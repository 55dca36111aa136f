#include "metrics/pose_errors.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace posebench {
namespace {

// Points on the surface of a cylinder around the z axis (radius 3 cm, height 10 cm).
std::vector<Eigen::Vector3d> SampledCylinder(int rings, int per_ring) {
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < rings; ++r) {
    for (int k = 0; k < per_ring; ++k) {
      const double angle = 2.0 * M_PI * k / per_ring;
      points.emplace_back(0.03 * std::cos(angle), 0.03 * std::sin(angle),
                          -0.05 + 0.1 * r / (rings - 1));
    }
  }
  return points;
}

Rigid3 Pose(double angle_rad, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return Rigid3{Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix(), t};
}

TEST(PoseErrors, IdentityIsZero) {
  const auto index = ModelIndex::Create(SampledCylinder(5, 36));
  const Rigid3 gt = Pose(0.4, {1, 2, 3}, {0.05, -0.02, 0.8});
  const PoseErrors e = ComputePoseErrors(*index, gt, gt, kYcbvCamera1);
  EXPECT_EQ(e.add, 0.0);
  EXPECT_NEAR(e.adds, 0.0, 1e-15);  // est^-1 * gt is the identity up to rounding
  EXPECT_NEAR(e.rot_err_deg, 0.0, 1e-6);
  EXPECT_EQ(e.trans_err_m, 0.0);
  EXPECT_EQ(e.proj_err_px, 0.0);
}

TEST(PoseErrors, ProjectionErrorAloneHasTheSameBits) {
  const auto index = ModelIndex::Create(SampledCylinder(5, 36));
  const Rigid3 gt = Pose(0.4, {1, 2, 3}, {0.05, -0.02, 0.8});
  const Rigid3 est = Pose(0.5, {1, 2, 2.5}, {0.06, -0.01, 0.82});
  const double alone = ProjectionError(index->points(), gt, est, kYcbvCamera1);
  EXPECT_GT(alone, 1.0);
  EXPECT_EQ(alone, ComputePoseErrors(*index, gt, est, kYcbvCamera1).proj_err_px);
  // A ring of the cylinder in the camera's plane z = 0: no projection, +inf (not NaN).
  const Rigid3 in_plane = Pose(0.0, {0, 0, 1}, {0.0, 0.0, 0.0});
  EXPECT_EQ(ProjectionError(index->points(), gt, in_plane, kYcbvCamera1), PoseErrors::kInf);
}

TEST(PoseErrors, PureTranslationGivesAddEqualToDistance) {
  const auto index = ModelIndex::Create(SampledCylinder(5, 36));
  const Rigid3 gt = Pose(0.4, {1, 2, 3}, {0.05, -0.02, 0.8});
  Rigid3 est = gt;
  est.translation += Eigen::Vector3d(0.006, 0.0, 0.008);  // 1 cm
  const PoseErrors e = ComputePoseErrors(*index, gt, est, kYcbvCamera1);
  EXPECT_NEAR(e.add, 0.01, 1e-15);
  EXPECT_NEAR(e.trans_err_m, 0.01, 1e-15);
  EXPECT_LE(e.adds, e.add);
  EXPECT_NEAR(e.rot_err_deg, 0.0, 1e-6);
  EXPECT_GT(e.proj_err_px, 0.0);
}

TEST(PoseErrors, RotationAboutCylinderAxisHasZeroAddsButPositiveAdd) {
  const int per_ring = 36;
  const auto index = ModelIndex::Create(SampledCylinder(5, per_ring));
  const Rigid3 gt = Pose(0.3, {0, 1, 1}, {0.0, 0.0, 0.9});
  // Rotating by exactly one sampling step maps the sampled cylinder onto itself.
  const Rigid3 est = gt * Pose(2.0 * M_PI / per_ring, {0, 0, 1}, Eigen::Vector3d::Zero());
  const PoseErrors e = ComputePoseErrors(*index, gt, est, kYcbvCamera1);
  EXPECT_LT(e.adds, 1e-12);
  EXPECT_GT(e.add, 0.005);
  EXPECT_NEAR(e.rot_err_deg, 10.0, 1e-9);
}

TEST(PoseErrors, InvalidEstimateIsAFailure) {
  const auto index = ModelIndex::Create(SampledCylinder(2, 8));
  const PoseOrDefect zero = Rigid3FromQuaternion({0, 0, 0, 0}, Eigen::Vector3d(0, 0, 1));
  const PoseErrors e = ComputePoseErrors(*index, Rigid3::Identity(), zero, kYcbvCamera1);
  EXPECT_TRUE(e.IsFailure());
  EXPECT_TRUE(std::isinf(e.adds) && std::isinf(e.rot_err_deg) && std::isinf(e.proj_err_px));
}

TEST(PoseErrors, UnnormalisedQuaternionGivesSameErrors) {
  const auto index = ModelIndex::Create(SampledCylinder(5, 36));
  const Rigid3 gt = Pose(0.2, {1, 0, 0}, {0, 0, 1});
  const PoseOrDefect a = Rigid3FromQuaternion({0.9, 0.1, 0.2, 0.3}, Eigen::Vector3d(0.01, 0, 1));
  const PoseOrDefect b =
      Rigid3FromQuaternion({0.09, 0.01, 0.02, 0.03}, Eigen::Vector3d(0.01, 0, 1));
  const PoseOrDefect c =
      Rigid3FromQuaternion({-0.9, -0.1, -0.2, -0.3}, Eigen::Vector3d(0.01, 0, 1));
  const PoseErrors ea = ComputePoseErrors(*index, gt, a, kYcbvCamera1);
  const PoseErrors eb = ComputePoseErrors(*index, gt, b, kYcbvCamera1);
  const PoseErrors ec = ComputePoseErrors(*index, gt, c, kYcbvCamera1);
  EXPECT_NEAR(ea.add, eb.add, 1e-14);
  EXPECT_NEAR(ea.add, ec.add, 1e-14);
  EXPECT_NEAR(ea.adds, ec.adds, 1e-14);
}

TEST(PoseErrors, AddOrAdds) {
  PoseErrors e;
  e.add = 2.0;
  e.adds = 1.0;
  EXPECT_EQ(e.AddOrAdds(true), 1.0);
  EXPECT_EQ(e.AddOrAdds(false), 2.0);
}

// ADD and the projection error are summed by the ModelIndex kernels eight (AVX-512) or four
// (AVX2) points a lane, or one at a time; both must give, bit for bit, the plain per-point formula
// with Eigen.
TEST(PoseErrors, KernelSumsEqualThePlainFormulaBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-0.12, 0.12);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 1001; ++i) cloud.emplace_back(coord(rng), coord(rng), coord(rng));
  std::vector<SimdPath> paths = {SimdPath::kPortable};
  if (SimdAvx2Supported()) paths.push_back(SimdPath::kAvx2);
  if (SimdAvx512Supported()) paths.push_back(SimdPath::kAvx512);
  for (const SimdPath path : paths) {
    const auto index = ModelIndex::Create(cloud, {.simd = path});
    for (int trial = 0; trial < 50; ++trial) {
      const Rigid3 gt = Pose(coord(rng) * 20, {coord(rng), coord(rng), 1.0},
                             {coord(rng), coord(rng), 0.6 + coord(rng)});
      const Rigid3 est = Pose(coord(rng) * 20, {1.0, coord(rng), coord(rng)},
                              {coord(rng), coord(rng), 0.6 + coord(rng)});
      double add = 0.0, proj = 0.0;
      for (const Eigen::Vector3d& p : cloud) {
        const Eigen::Vector3d x_est = est * p;
        const Eigen::Vector3d x_gt = gt * p;
        add += (x_est - x_gt).norm();
        proj += (kYcbvCamera1.Project(x_est) - kYcbvCamera1.Project(x_gt)).norm();
      }
      double add_sum = -1.0, proj_sum = -1.0;
      index->SumPointErrors(est, gt, kYcbvCamera1, &add_sum, &proj_sum);
      EXPECT_EQ(add_sum, add) << index->simd_path() << " trial " << trial;
      EXPECT_EQ(proj_sum, proj) << index->simd_path() << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace posebench
