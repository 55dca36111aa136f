// Rigid transforms and quaternions. Convention (COLMAP): a transform is named target_from_source,
// x_in_cam = cam_from_model * x_in_model = R * x_in_model + t, metres. Quaternions are w-first
// (q_wxyz).
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace posebench {

struct Rigid3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  static Rigid3 Identity() { return Rigid3{}; }
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  Rigid3 operator*(const Rigid3& other) const {
    return Rigid3{rotation * other.rotation, rotation * other.translation + translation};
  }
  Rigid3 Inverse() const {
    return Rigid3{rotation.transpose(), -(rotation.transpose() * translation)};
  }
};

// Why a pose could not be made. Invalid estimates are counted as failures (all errors +inf).
enum class PoseDefect { kNone, kNonFinite, kZeroQuaternion, kNotARotation };
const char* PoseDefectName(PoseDefect defect);

// Quaternion [qw qx qy qz] (normalised here: PoseCNN's `poses` quaternions have norms 0.008-1.62)
// plus translation in metres. A quaternion with norm below 1e-12, or any non-finite value, is a
// defect, not a pose.
struct PoseOrDefect {
  Rigid3 pose;
  PoseDefect defect = PoseDefect::kNone;
  bool ok() const { return defect == PoseDefect::kNone; }
};
PoseOrDefect Rigid3FromQuaternion(const std::array<double, 4>& q_wxyz,
                                  const Eigen::Vector3d& translation);

// How a rotation matrix read from a file is used. The YCB-Video toolbox and bop_toolkit use the
// matrices as stored (real ground truth is stored rounded, off a rotation by ~1e-6), so that is
// the default; kNearestRotation replaces the matrix by the nearest rotation (SVD, U V^T).
enum class RotationMode { kAsStored, kNearestRotation };
const char* RotationModeName(RotationMode mode);  // "as-stored" | "nearest-rotation"

// Max abs entry of R^T R - I that a stored rotation may have (float32 storage and rounding
// stay far below it).
inline constexpr double kRotationTolerance = 1e-3;

// A rotation matrix from a file (BOP R, meta.mat poses). It must be finite and orthonormal
// within `tolerance` (max abs entry of R^T R - I) with det > 0, else a kNotARotation defect;
// it is then used as stored, or re-orthonormalised with kNearestRotation.
PoseOrDefect Rigid3FromMatrix(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                              double tolerance = kRotationTolerance,
                              RotationMode mode = RotationMode::kAsStored);

std::array<double, 4> QuaternionWxyzFromRotation(const Eigen::Matrix3d& rotation);

// Rotation error in degrees: acos(clamp((trace(R_a R_b^T) - 1) / 2, -1, 1)).
double RotationErrorDeg(const Eigen::Matrix3d& rotation_a, const Eigen::Matrix3d& rotation_b);

}  // namespace posebench
