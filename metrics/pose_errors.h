// Per-estimate pose errors (pure functions; scoring, I/O and dataset constants live elsewhere,
// as in bop_toolkit). Formulas follow the YCB-Video toolbox (evaluate_poses_keyframe.m):
//   ADD   = mean_p ||(R_e p + t_e) - (R_g p + t_g)||
//   ADD-S = mean_p min_q ||(R_g p + t_g) - (R_e q + t_e)||   (ground-truth point to nearest
//           estimated point, as the toolbox and bop_toolkit do)
//   rotation error (deg) = acos(clamp((trace(R_e R_g^T) - 1) / 2, -1, 1))
//   translation error (m) = ||t_e - t_g||
//   projection error (px) = mean_p ||pi(K, R_e p + t_e) - pi(K, R_g p + t_g)||
#pragma once

#include <limits>

#include "core/camera.h"
#include "core/rigid3.h"
#include "metrics/model_index.h"

namespace posebench {

struct PoseErrors {
  double add = kInf;
  double adds = kInf;
  double rot_err_deg = kInf;
  double trans_err_m = kInf;
  double proj_err_px = kInf;

  static constexpr double kInf = std::numeric_limits<double>::infinity();
  // A missed detection or an invalid estimate: every error is +inf.
  static PoseErrors Failure() { return PoseErrors{}; }
  bool IsFailure() const { return add == kInf; }
  // ADD(-S): ADD-S for objects of the symmetric set, ADD for the others.
  double AddOrAdds(bool symmetric) const { return symmetric ? adds : add; }
};

// Errors of a valid estimate against the ground truth for the model in `model`.
PoseErrors ComputePoseErrors(const ModelIndex& model, const Rigid3& cam_from_model_gt,
                             const Rigid3& cam_from_model_est, const Intrinsics& intrinsics);

// As above; an invalid estimate (zero quaternion, non-finite value) yields Failure().
PoseErrors ComputePoseErrors(const ModelIndex& model, const Rigid3& cam_from_model_gt,
                             const PoseOrDefect& estimate, const Intrinsics& intrinsics);

double Add(std::span<const Eigen::Vector3d> points, const Rigid3& gt, const Rigid3& est);
// The projection error alone (ComputePoseErrors' proj_err_px, the same bits): the mean pixel
// distance of the points projected with both poses, +inf when a point has no projection (z = 0).
double ProjectionError(std::span<const Eigen::Vector3d> points, const Rigid3& gt, const Rigid3& est,
                       const Intrinsics& intrinsics);

}  // namespace posebench
