#include "core/camera.h"

#include <cmath>

namespace posebench {

Eigen::Matrix3d Intrinsics::Matrix() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

Intrinsics Intrinsics::FromMatrix(const Eigen::Matrix3d& k) {
  return Intrinsics{k(0, 0), k(1, 1), k(0, 2), k(1, 2)};
}

bool Intrinsics::IsValid() const {
  return std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy) &&
         fx > 0.0 && fy > 0.0;
}

}  // namespace posebench
