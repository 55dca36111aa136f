#include "core/rigid3.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/SVD>

namespace posebench {

const char* PoseDefectName(PoseDefect defect) {
  switch (defect) {
    case PoseDefect::kNone:
      return "none";
    case PoseDefect::kNonFinite:
      return "non-finite value";
    case PoseDefect::kZeroQuaternion:
      return "zero quaternion";
    case PoseDefect::kNotARotation:
      return "not a rotation matrix";
  }
  return "unknown";
}

PoseOrDefect Rigid3FromQuaternion(const std::array<double, 4>& q_wxyz,
                                  const Eigen::Vector3d& translation) {
  PoseOrDefect out;
  for (double v : q_wxyz) {
    if (!std::isfinite(v)) out.defect = PoseDefect::kNonFinite;
  }
  if (!translation.allFinite()) out.defect = PoseDefect::kNonFinite;
  if (!out.ok()) return out;
  const Eigen::Quaterniond q(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
  const double norm = q.norm();
  if (!(norm > 1e-12)) {
    out.defect = PoseDefect::kZeroQuaternion;
    return out;
  }
  out.pose.rotation = q.normalized().toRotationMatrix();
  out.pose.translation = translation;
  return out;
}

const char* RotationModeName(RotationMode mode) {
  switch (mode) {
    case RotationMode::kAsStored:
      return "as-stored";
    case RotationMode::kNearestRotation:
      return "nearest-rotation";
  }
  return "unknown";
}

PoseOrDefect Rigid3FromMatrix(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                              double tolerance, RotationMode mode) {
  PoseOrDefect out;
  if (!rotation.allFinite() || !translation.allFinite()) {
    out.defect = PoseDefect::kNonFinite;
    return out;
  }
  const double orthogonality =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > tolerance || rotation.determinant() <= 0.0) {
    out.defect = PoseDefect::kNotARotation;
    return out;
  }
  out.pose.translation = translation;
  if (mode == RotationMode::kAsStored) {
    out.pose.rotation = rotation;
    return out;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  out.pose.rotation = svd.matrixU() * svd.matrixV().transpose();
  return out;
}

std::array<double, 4> QuaternionWxyzFromRotation(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  return {q.w(), q.x(), q.y(), q.z()};
}

double RotationErrorDeg(const Eigen::Matrix3d& rotation_a, const Eigen::Matrix3d& rotation_b) {
  const double cos_angle =
      std::clamp(((rotation_a * rotation_b.transpose()).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cos_angle) * 180.0 / std::numbers::pi;
}

}  // namespace posebench
