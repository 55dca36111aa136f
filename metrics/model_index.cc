#include "metrics/model_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>
#include <nanoflann.hpp>

#include "core/error.h"

namespace posebench {
namespace {

// The tree stores points in its own leaf order (tree_points), so that one leaf's points are
// adjacent in memory and the queries of one leaf run one after another.
struct PointCloud {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return (*points)[index][static_cast<Eigen::Index>(dim)];
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bbox*/) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                   PointCloud, 3, size_t>;

// A 1-NN result set seeded with a known candidate: its distance is an upper bound from the
// start, so the search prunes every cell farther than it. Exact: the seed is a real model point
// and is replaced by anything strictly closer.
class SeededNearest {
 public:
  using DistanceType = double;
  using IndexType = size_t;
  using CountType = size_t;

  SeededNearest(size_t index, double dist2) : index_(index), dist2_(dist2) {}
  size_t size() const { return 1; }
  bool full() const { return true; }
  bool addPoint(double dist2, size_t index) {
    if (dist2 < dist2_) {
      dist2_ = dist2;
      index_ = index;
    }
    return true;
  }
  double worstDist() const { return dist2_; }
  size_t index() const { return index_; }
  double dist2() const { return dist2_; }

 private:
  size_t index_;
  double dist2_;
};

}  // namespace

bool ModelIndexOptions::Check(std::string* error) const {
  if (leaf_size < 1 || leaf_size > 1024) {
    if (error != nullptr) {
      *error = fmt::format("ModelIndexOptions.leaf_size = {}: must be in [1, 1024]", leaf_size);
    }
    return false;
  }
  return true;
}

struct ModelIndex::Tree {
  std::vector<Eigen::Vector3d> tree_points;  // points_ permuted into leaf order
  PointCloud cloud;
  std::unique_ptr<KdTree> kdtree;

  void Build(int leaf_size) {
    cloud.points = &tree_points;
    kdtree = std::make_unique<KdTree>(
        3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(leaf_size)));
  }
};

std::unique_ptr<ModelIndex> ModelIndex::Create(std::vector<Eigen::Vector3d> points_in_model,
                                               const ModelIndexOptions& options) {
  std::string error;
  POSEBENCH_CHECK_MSG(options.Check(&error), error);
  POSEBENCH_CHECK(!points_in_model.empty());
  for (const Eigen::Vector3d& p : points_in_model) POSEBENCH_CHECK(p.allFinite());

  std::unique_ptr<ModelIndex> index(new ModelIndex());
  index->points_ = std::move(points_in_model);
  index->tree_ = std::make_unique<Tree>();
  Tree& tree = *index->tree_;
  // First build: learn the leaf order. Second build over the points in that order: the same
  // splits (the construction is deterministic in the point set and order within leaves does not
  // change the splits' sequence of cells), now with contiguous leaves.
  tree.tree_points = index->points_;
  tree.Build(options.leaf_size);
  std::vector<Eigen::Vector3d> ordered;
  ordered.reserve(index->points_.size());
  for (size_t i : tree.kdtree->vAcc) ordered.push_back(index->points_[i]);
  tree.tree_points = std::move(ordered);
  tree.Build(options.leaf_size);
  return index;
}

ModelIndex::~ModelIndex() = default;

std::pair<size_t, double> ModelIndex::Nearest(const Eigen::Vector3d& x) const {
  SeededNearest result(0, std::numeric_limits<double>::max());
  tree_->kdtree->findNeighbors(result, x.data(), nanoflann::SearchParams());
  return {result.index(), result.dist2()};
}

double ModelIndex::MeanNearestDistance(const Rigid3& a_from_b) const {
  const std::vector<Eigen::Vector3d>& pts = tree_->tree_points;
  const KdTree& kdtree = *tree_->kdtree;
  const nanoflann::SearchParams params;
  double sum = 0.0;
  size_t previous = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d x = a_from_b * pts[i];
    // Seed with the better of two real candidates: the point itself (near-ground-truth poses
    // move each point only a little) and the previous query's answer (queries arrive in leaf
    // order, so neighbours of consecutive queries are close whatever the rotation).
    const double self_dist2 = (x - pts[i]).squaredNorm();
    const double prev_dist2 = (x - pts[previous]).squaredNorm();
    SeededNearest result = self_dist2 <= prev_dist2 ? SeededNearest(i, self_dist2)
                                                    : SeededNearest(previous, prev_dist2);
    kdtree.findNeighbors(result, x.data(), params);
    previous = result.index();
    sum += std::sqrt(result.dist2());
  }
  return sum / static_cast<double>(pts.size());
}

double MeanNearestDistanceBruteForce(std::span<const Eigen::Vector3d> points,
                                     const Rigid3& a_from_b) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d x = a_from_b * p;
    double best = std::numeric_limits<double>::max();
    for (const Eigen::Vector3d& q : points) best = std::min(best, (x - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(points.size());
}

}  // namespace posebench
