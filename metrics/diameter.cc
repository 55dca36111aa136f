#include "metrics/diameter.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace posebench {

double ModelDiameterBruteForce(std::span<const Eigen::Vector3d> points) {
  double best2 = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      best2 = std::max(best2, (points[i] - points[j]).squaredNorm());
    }
  }
  return std::sqrt(best2);
}

double ModelDiameter(std::span<const Eigen::Vector3d> points) {
  if (points.size() < 2) return 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  struct Entry {
    double radius;
    size_t index;
  };
  std::vector<Entry> order;
  order.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) order.push_back({(points[i] - centroid).norm(), i});
  // Farthest from the centroid first; ties by index so the visit order is deterministic.
  std::sort(order.begin(), order.end(), [](const Entry& a, const Entry& b) {
    return a.radius != b.radius ? a.radius > b.radius : a.index < b.index;
  });
  double best2 = 0.0;
  for (size_t a = 0; a < order.size(); ++a) {
    // Every later pair has r_a' + r_b <= 2 r_a: nothing further can beat the best.
    if (2.0 * order[a].radius * 2.0 * order[a].radius < best2) break;
    const Eigen::Vector3d& p = points[order[a].index];
    for (size_t b = a + 1; b < order.size(); ++b) {
      const double bound = order[a].radius + order[b].radius;
      if (bound * bound < best2) break;  // radii only decrease from here
      best2 = std::max(best2, (p - points[order[b].index]).squaredNorm());
    }
  }
  return std::sqrt(best2);
}

}  // namespace posebench
