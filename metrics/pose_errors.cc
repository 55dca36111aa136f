#include "metrics/pose_errors.h"

#include <cmath>

namespace posebench {

double Add(std::span<const Eigen::Vector3d> points, const Rigid3& gt, const Rigid3& est) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) sum += ((est * p) - (gt * p)).norm();
  return sum / static_cast<double>(points.size());
}

PoseErrors ComputePoseErrors(const ModelIndex& model, const Rigid3& cam_from_model_gt,
                             const Rigid3& cam_from_model_est, const Intrinsics& intrinsics) {
  PoseErrors errors;
  double add_sum = 0.0;
  double proj_sum = 0.0;
  model.SumPointErrors(cam_from_model_est, cam_from_model_gt, intrinsics, &add_sum, &proj_sum);
  const double n = static_cast<double>(model.size());
  errors.add = add_sum / n;
  // A point behind the camera has no projection; the error is then +inf, not NaN.
  errors.proj_err_px = std::isfinite(proj_sum) ? proj_sum / n : PoseErrors::kInf;
  errors.adds = model.MeanNearestDistance(cam_from_model_gt, cam_from_model_est);
  errors.rot_err_deg = RotationErrorDeg(cam_from_model_est.rotation, cam_from_model_gt.rotation);
  errors.trans_err_m = (cam_from_model_est.translation - cam_from_model_gt.translation).norm();
  return errors;
}

double ProjectionError(std::span<const Eigen::Vector3d> points, const Rigid3& gt, const Rigid3& est,
                       const Intrinsics& intrinsics) {
  double proj_sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    proj_sum += (intrinsics.Project(est * p) - intrinsics.Project(gt * p)).norm();
  }
  const double n = static_cast<double>(points.size());
  return std::isfinite(proj_sum) ? proj_sum / n : PoseErrors::kInf;
}

PoseErrors ComputePoseErrors(const ModelIndex& model, const Rigid3& cam_from_model_gt,
                             const PoseOrDefect& estimate, const Intrinsics& intrinsics) {
  if (!estimate.ok()) return PoseErrors::Failure();
  return ComputePoseErrors(model, cam_from_model_gt, estimate.pose, intrinsics);
}

}  // namespace posebench
