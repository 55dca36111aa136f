// Fusion of one object's pose estimates over a window (temporal_smoother.cc), kept apart so that
// the geometry is tested on its own.
#pragma once

#include <array>
#include <vector>

#include "core/rigid3.h"

namespace posebench {

struct TimedPose {
  double time = 0.0;  // frame number
  Rigid3 cam_from_model;
};

struct FusionThresholds {
  double max_translation_m = 0.05;
  double max_rotation_rad = 0.5;
};

// Whether `past` is within the thresholds of `current` (translation distance, rotation angle).
bool IsInlier(const Rigid3& current, const Rigid3& past, const FusionThresholds& thresholds);

// The rotation whose quaternion is the dominant eigenvector of sum q q^T (Markley et al. 2007,
// "Averaging Quaternions"): invariant to the sign of each q; the result's sign is aligned with
// the first quaternion.
Eigen::Matrix3d AverageRotation(const std::vector<Eigen::Matrix3d>& rotations);

// A static object seen in the current camera: `past` already moved into it. The inliers and the
// current estimate are averaged: rotation by AverageRotation, translation by the mean.
Rigid3 FuseStatic(const TimedPose& current, const std::vector<TimedPose>& past,
                  const FusionThresholds& thresholds);

// Constant velocity: among the inliers and the current estimate, translation is fitted linearly
// in time (least squares), rotation linearly in the tangent space of the current estimate
// (r_k = log(R_current^T R_k)); both are evaluated at the current time. With one pose (or all
// at one time) the mean is used.
Rigid3 FuseConstantVelocity(const TimedPose& current, const std::vector<TimedPose>& past,
                            const FusionThresholds& thresholds);

}  // namespace posebench
