#include "baselines/temporal_fusion.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace posebench {
namespace {

Eigen::Vector3d LogSo3(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// Least-squares line through (time_k, value_k), evaluated at `at`; the mean when the times do
// not spread.
template <typename Vector>
Vector FitLine(const std::vector<double>& times, const std::vector<Vector>& values, double at) {
  const double n = static_cast<double>(times.size());
  double mean_t = 0.0;
  Vector mean_v = Vector::Zero();
  for (size_t k = 0; k < times.size(); ++k) {
    mean_t += times[k] / n;
    mean_v += values[k] / n;
  }
  double stt = 0.0;
  Vector stv = Vector::Zero();
  for (size_t k = 0; k < times.size(); ++k) {
    stt += (times[k] - mean_t) * (times[k] - mean_t);
    stv += (times[k] - mean_t) * (values[k] - mean_v);
  }
  if (stt <= 0.0) return mean_v;
  return mean_v + (stv / stt) * (at - mean_t);
}

}  // namespace

bool IsInlier(const Rigid3& current, const Rigid3& past, const FusionThresholds& thresholds) {
  if ((current.translation - past.translation).norm() > thresholds.max_translation_m) return false;
  const double cos_angle =
      std::clamp(((current.rotation.transpose() * past.rotation).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cos_angle) <= thresholds.max_rotation_rad;
}

Eigen::Matrix3d AverageRotation(const std::vector<Eigen::Matrix3d>& rotations) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  Eigen::Vector4d first = Eigen::Vector4d::Zero();
  for (size_t k = 0; k < rotations.size(); ++k) {
    const std::array<double, 4> q = QuaternionWxyzFromRotation(rotations[k]);
    const Eigen::Vector4d v(q[0], q[1], q[2], q[3]);
    if (k == 0) first = v;
    m += v * v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(m);
  Eigen::Vector4d q = solver.eigenvectors().col(3);  // eigenvalues ascending
  if (q.dot(first) < 0.0) q = -q;                    // sign alignment with the first
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

Rigid3 FuseStatic(const TimedPose& current, const std::vector<TimedPose>& past,
                  const FusionThresholds& thresholds) {
  std::vector<Eigen::Matrix3d> rotations = {current.cam_from_model.rotation};
  Eigen::Vector3d sum = current.cam_from_model.translation;
  for (const TimedPose& p : past) {
    if (!IsInlier(current.cam_from_model, p.cam_from_model, thresholds)) continue;
    rotations.push_back(p.cam_from_model.rotation);
    sum += p.cam_from_model.translation;
  }
  if (rotations.size() == 1) return current.cam_from_model;
  return Rigid3{AverageRotation(rotations), sum / static_cast<double>(rotations.size())};
}

Rigid3 FuseConstantVelocity(const TimedPose& current, const std::vector<TimedPose>& past,
                            const FusionThresholds& thresholds) {
  std::vector<double> times = {current.time};
  std::vector<Eigen::Vector3d> translations = {current.cam_from_model.translation};
  std::vector<Eigen::Vector3d> tangents = {Eigen::Vector3d::Zero()};
  const Eigen::Matrix3d current_inverse = current.cam_from_model.rotation.transpose();
  for (const TimedPose& p : past) {
    if (!IsInlier(current.cam_from_model, p.cam_from_model, thresholds)) continue;
    times.push_back(p.time);
    translations.push_back(p.cam_from_model.translation);
    tangents.push_back(LogSo3(current_inverse * p.cam_from_model.rotation));
  }
  if (times.size() == 1) return current.cam_from_model;
  return Rigid3{current.cam_from_model.rotation * ExpSo3(FitLine(times, tangents, current.time)),
                FitLine(times, translations, current.time)};
}

}  // namespace posebench
