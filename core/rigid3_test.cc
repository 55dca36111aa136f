#include "core/rigid3.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace posebench {
namespace {

TEST(Rigid3, UnnormalisedQuaternionIsNormalised) {
  // PoseCNN's `poses` quaternions have norms between 0.008 and 1.62.
  const Eigen::Vector3d t(0.1, -0.2, 0.8);
  const PoseOrDefect a = Rigid3FromQuaternion({0.9, 0.1, -0.3, 0.2}, t);
  const PoseOrDefect b = Rigid3FromQuaternion({0.9 * 0.01, 0.1 * 0.01, -0.3 * 0.01, 0.2 * 0.01}, t);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_LT((a.pose.rotation - b.pose.rotation).norm(), 1e-12);
  EXPECT_NEAR(a.pose.rotation.determinant(), 1.0, 1e-12);
  EXPECT_EQ(a.pose.translation, t);
}

TEST(Rigid3, NegativeWIsTheSameRotation) {
  const PoseOrDefect a = Rigid3FromQuaternion({0.5, 0.5, -0.5, 0.5}, Eigen::Vector3d::Zero());
  const PoseOrDefect b = Rigid3FromQuaternion({-0.5, -0.5, 0.5, -0.5}, Eigen::Vector3d::Zero());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((a.pose.rotation - b.pose.rotation).norm(), 1e-12);
}

TEST(Rigid3, ZeroAndNonFiniteAreDefects) {
  EXPECT_EQ(Rigid3FromQuaternion({0, 0, 0, 0}, Eigen::Vector3d::Zero()).defect,
            PoseDefect::kZeroQuaternion);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Rigid3FromQuaternion({1, nan, 0, 0}, Eigen::Vector3d::Zero()).defect,
            PoseDefect::kNonFinite);
  EXPECT_EQ(Rigid3FromQuaternion({1, 0, 0, 0},
                                 Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0))
                .defect,
            PoseDefect::kNonFinite);
}

TEST(Rigid3, MatrixChecksOrthonormality) {
  Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_TRUE(Rigid3FromMatrix(r, Eigen::Vector3d::Zero()).ok());
  EXPECT_EQ(Rigid3FromMatrix(2.0 * r, Eigen::Vector3d::Zero()).defect, PoseDefect::kNotARotation);
  EXPECT_EQ(Rigid3FromMatrix(-r, Eigen::Vector3d::Zero()).defect, PoseDefect::kNotARotation);
  const Eigen::Matrix3d noisy = r + Eigen::Matrix3d::Constant(1e-5);
  // Default: used as stored (the toolbox's and bop_toolkit's convention), bit for bit.
  const PoseOrDefect stored = Rigid3FromMatrix(noisy, Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(stored.ok());
  EXPECT_TRUE(stored.pose.rotation == noisy);
  EXPECT_TRUE(stored.pose.translation == Eigen::Vector3d(1, 2, 3));
  // Still refused beyond the tolerance, in both modes.
  const Eigen::Matrix3d bad = r + Eigen::Matrix3d::Constant(1e-2);
  EXPECT_EQ(Rigid3FromMatrix(bad, Eigen::Vector3d::Zero()).defect, PoseDefect::kNotARotation);
  EXPECT_EQ(Rigid3FromMatrix(bad, Eigen::Vector3d::Zero(), kRotationTolerance,
                             RotationMode::kNearestRotation)
                .defect,
            PoseDefect::kNotARotation);
  const PoseOrDefect fixed = Rigid3FromMatrix(noisy, Eigen::Vector3d::Zero(), kRotationTolerance,
                                              RotationMode::kNearestRotation);
  ASSERT_TRUE(fixed.ok());
  EXPECT_GT((fixed.pose.rotation - noisy).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(
      (fixed.pose.rotation.transpose() * fixed.pose.rotation - Eigen::Matrix3d::Identity()).norm(),
      1e-12);
}

TEST(Rigid3, InverseAndCompose) {
  const Rigid3 a{Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix(), {1, 2, 3}};
  const Rigid3 identity = a * a.Inverse();
  EXPECT_LT((identity.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT(identity.translation.norm(), 1e-12);
}

TEST(Rigid3, RotationErrorDeg) {
  const Eigen::Matrix3d a = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(RotationErrorDeg(a, Eigen::Matrix3d::Identity()), 0.25 * 180.0 / M_PI, 1e-9);
  EXPECT_EQ(RotationErrorDeg(a, a), 0.0);
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(RotationErrorDeg(flip, Eigen::Matrix3d::Identity()), 180.0, 1e-6);
}

TEST(Rigid3, QuaternionRoundTrip) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const PoseOrDefect back =
      Rigid3FromQuaternion(QuaternionWxyzFromRotation(r), Eigen::Vector3d::Zero());
  ASSERT_TRUE(back.ok());
  EXPECT_LT((back.pose.rotation - r).norm(), 1e-12);
}

}  // namespace
}  // namespace posebench
