// Pinhole intrinsics. YCB-Video's two cameras: frames of scenes 0000-0059 use kYcbvCamera1
// (all test keyframes 0048-0059); scenes 0060-0091 use kYcbvCamera2.
#pragma once

#include <Eigen/Core>

namespace posebench {

struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  Eigen::Matrix3d Matrix() const;
  static Intrinsics FromMatrix(const Eigen::Matrix3d& k);
  // Pixel coordinates of a point in the camera frame (z > 0 expected; z <= 0 gives inf/nan).
  Eigen::Vector2d Project(const Eigen::Vector3d& x_in_cam) const {
    return {fx * x_in_cam.x() / x_in_cam.z() + cx, fy * x_in_cam.y() / x_in_cam.z() + cy};
  }
  bool IsValid() const;
};

inline constexpr Intrinsics kYcbvCamera1{1066.778, 1067.487, 312.9869, 241.3109};
inline constexpr Intrinsics kYcbvCamera2{1077.836, 1078.189, 323.7872, 279.6921};

}  // namespace posebench
