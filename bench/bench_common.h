// What the ADD-S benchmarks share (bench/adds_bench.cc, bench/adds_scaling_bench.cc): the pose
// draws, the reference that rebuilds a tree per pose as the YCB-Video toolbox and bop_toolkit do,
// and the machine's load printed with the results (docs/performance.md).
#pragma once

#include <cmath>
#include <cstdlib>
#include <random>
#include <span>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include "core/rigid3.h"

namespace posebench::bench {

inline constexpr double kNearAngleRad = 5.0 * M_PI / 180.0;
inline constexpr double kNearTranslationM = 0.01;

inline Eigen::Matrix3d UniformRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

inline Eigen::Vector3d UnitVector(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

// The estimate for a ground truth: near_gt rotates by exactly 5 degrees about a random axis and
// shifts by exactly 1 cm; otherwise an independent uniform rotation, shifted by 1 cm.
inline Rigid3 DrawEstimate(std::mt19937_64& rng, const Rigid3& cam_from_model_gt, bool near_gt) {
  Rigid3 est;
  est.rotation = near_gt ? Eigen::Matrix3d(Eigen::AngleAxisd(kNearAngleRad, UnitVector(rng)) *
                                           cam_from_model_gt.rotation)
                         : UniformRotation(rng);
  est.translation = cam_from_model_gt.translation + kNearTranslationM * UnitVector(rng);
  return est;
}

// (b) of the benchmarks, the toolbox / bop_toolkit way: a nanoflann tree (its default leaf size,
// 10) built on the estimated points in the camera frame for every pose, then one k=1 query per
// ground-truth point.
struct CameraCloud {
  std::vector<Eigen::Vector3d> points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return points[index][static_cast<Eigen::Index>(dim)];
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bbox*/) const {
    return false;
  }
};
using CameraTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CameraCloud>,
                                        CameraCloud, 3, size_t>;

inline double AddsRebuiltTree(std::span<const Eigen::Vector3d> points,
                              const Rigid3& cam_from_model_gt, const Rigid3& cam_from_model_est) {
  CameraCloud est;
  est.points.reserve(points.size());
  for (const Eigen::Vector3d& p : points) est.points.push_back(cam_from_model_est * p);
  const CameraTree tree(3, est, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d x_in_cam = cam_from_model_gt * p;
    size_t nearest = 0;
    double dist2 = 0.0;
    tree.knnSearch(x_in_cam.data(), 1, &nearest, &dist2);
    sum += std::sqrt(dist2);
  }
  return sum / static_cast<double>(points.size());
}

// "load average <when>: 1 5 15 min" (the machine is shared: docs/performance.md).
inline void PrintLoadAverage(const char* when) {
  double load[3] = {0.0, 0.0, 0.0};
  if (getloadavg(load, 3) == 3) {
    fmt::print("load average {}: {:.2f} {:.2f} {:.2f}\n", when, load[0], load[1], load[2]);
  }
}

}  // namespace posebench::bench
