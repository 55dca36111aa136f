// The index's model-frame queries: the exact nearest-neighbour Search, MeanNearestDistance
// (ADD-S in the model frame), SumPointErrors (ADD and the projection error), Nearest, and the
// brute-force reference they are tested against. The walks they share with the camera-frame
// ADD-S (model_index_certified.cc) are in model_index_search.h; the build is in model_index.cc.
#include "metrics/model_index.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "metrics/model_index_kernels.h"
#include "metrics/model_index_search.h"
#include "metrics/model_index_tree.h"

namespace posebench {

using model_index_internal::Node;
using model_index_internal::Scratch;
using model_index_internal::SumInEightLanes;
using model_index_internal::ThreadScratch;

namespace model_index_internal {

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

double SumInEightLanes(const double* v, size_t n) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (size_t k = 0; k < 8; ++k) s[k] += v[i + k];
  }
  for (size_t k = 0; i < n; ++i, ++k) s[k] += v[i];
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

}  // namespace model_index_internal

// Exact nearest neighbour of x: on entry (best, best_dist2) is a real candidate or
// (any, +inf); on exit the nearest point (leaf order) and its squared distance. A node is
// skipped only when its box is at least best_dist2 away, so nothing strictly closer is missed.
void ModelIndex::Tree::Search(double q0, double q1, double q2, uint32_t& best,
                              double& best_dist2) const {
  Walk(q0, q1, q2, best_dist2, [&](const Node& leaf) {
    for (uint32_t j = leaf.begin; j < leaf.end; ++j) {
      const double d0 = x0[j] - q0;
      const double d1 = x1[j] - q1;
      const double d2 = x2[j] - q2;
      const double dist2 = d0 * d0 + d1 * d1 + d2 * d2;
      if (dist2 < best_dist2) {
        best_dist2 = dist2;
        best = j;
      }
    }
  });
}

void ModelIndex::SumPointErrors(const Rigid3& est, const Rigid3& gt, const Intrinsics& camera,
                                double* add_sum, double* proj_sum) const {
  const auto row_major = [](const Rigid3& pose, double out[12]) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) out[3 * i + j] = pose.rotation(i, j);
      out[9 + i] = pose.translation(i);
    }
  };
  double e[12], g[12];
  row_major(est, e);
  row_major(gt, g);
  const double k[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
  tree_->kernels->point_errors(tree_->p0.data(), tree_->p1.data(), tree_->p2.data(),
                               static_cast<uint32_t>(points_.size()), e, g, k, add_sum, proj_sum);
}

std::pair<size_t, double> ModelIndex::Nearest(const Eigen::Vector3d& x) const {
  uint32_t best = 0;
  double best_dist2 = std::numeric_limits<double>::infinity();
  tree_->Search(x.x(), x.y(), x.z(), best, best_dist2);
  return {tree_->original[best], best_dist2};
}

// The queries are the model's own points moved rigidly, so they are processed one tree leaf at
// a time: the leaf's queries are close to each other and one traversal of the tree, pruned by
// the distance between the queries' box and each node's box, serves all of them. Every query
// keeps its own best squared distance; a reference leaf is scanned for a query only when its box
// is closer than that query's best, so the result is the exact nearest distance of every query.
// On a tree of few leaves the vector kernels replace the traversal by one pass over every
// leaf's box (FlatPassFn in metrics/model_index_kernels.h), all of it in one kernel call.
double ModelIndex::MeanNearestDistance(const Rigid3& a_from_b) const {
  const Tree& tree = *tree_;
  const Eigen::Matrix3d& r = a_from_b.rotation;
  const Eigen::Vector3d& t = a_from_b.translation;
  const double moved[12] = {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2),
                            r(2, 0), r(2, 1), r(2, 2), t.x(),   t.y(),   t.z()};
  const std::vector<Node>& nodes = tree.nodes;
  const double* x0 = tree.x0.data();
  const double* x1 = tree.x1.data();
  const double* x2 = tree.x2.data();

  // Query coordinates and best of one leaf, and the queries a reached leaf must
  // scan (compacted: s0, s1, s2, sbest, their indices in `active`); lengths a multiple of 4.
  const model_index_kernels::Kernels& kernels = *tree.kernels;
  const size_t stride = (tree.max_leaf_points + 3) & ~size_t{3};
  Scratch& scratch = ThreadScratch();
  scratch.buffer.resize(8 * stride);
  scratch.active.resize(stride);
  scratch.roots.resize(points_.size());
  double* roots = scratch.roots.data();  // the nearest distance of each point of points()
  uint32_t* active = scratch.active.data();

  if (kernels.flat_pass != nullptr && !tree.leaf_start.empty()) {
    const auto padded = static_cast<uint32_t>(tree.leaf_lo0.size());
    scratch.leaf_dist2.resize(padded);
    scratch.leaf_keys.resize(padded);
    scratch.keys.resize(padded);
    scratch.sorted.resize(padded);
    const model_index_kernels::FlatTree flat{x0,
                                             x1,
                                             x2,
                                             tree.leaf_start.data(),
                                             tree.leaf_lo0.data(),
                                             tree.leaf_lo1.data(),
                                             tree.leaf_lo2.data(),
                                             tree.leaf_hi0.data(),
                                             tree.leaf_hi1.data(),
                                             tree.leaf_hi2.data(),
                                             tree.original.data(),
                                             static_cast<uint32_t>(tree.leaves.size()),
                                             padded,
                                             static_cast<uint32_t>(stride)};
    const model_index_kernels::FlatScratch flat_scratch{
        scratch.buffer.data(),     active,
        scratch.leaf_dist2.data(), scratch.leaf_keys.data(),
        scratch.keys.data(),       scratch.sorted.data()};
    kernels.flat_pass(flat, moved, flat_scratch, roots);
  } else {
    double* q0 = scratch.buffer.data();
    double* q1 = q0 + stride;
    double* q2 = q1 + stride;
    double* best = q2 + stride;
    double* s0 = best + stride;
    double* s1 = s0 + stride;
    double* s2 = s1 + stride;
    double* sbest = s2 + stride;
    for (const uint32_t query_leaf : tree.leaves) {
      const uint32_t begin = nodes[query_leaf].begin;
      const uint32_t m = nodes[query_leaf].end - begin;
      const uint32_t m4 = (m + 3) & ~uint32_t{3};
      double lo[3], hi[3];
      // Max over the leaf's queries of their best squared distance; the queries are seeded with
      // their own point (a real candidate, close for near-ground-truth poses).
      double bound = kernels.move_leaf(x0, x1, x2, begin, m, moved, q0, q1, q2, best, lo, hi);
      // The queries whose best could improve in a reached leaf, scanned together (each against
      // every point of the leaf: the same operations per pair as a query-by-query scan).
      const auto visit_leaf = [&](const Node& leaf) {
        double others = 0.0;
        const uint32_t count = kernels.filter(leaf.lo, leaf.hi, q0, q1, q2, best, m4, s0, s1, s2,
                                              sbest, active, &others);
        if (count == 0) return;
        for (uint32_t i = count; i % 4 != 0; ++i) {  // padding lanes: a copy of the first query
          s0[i] = s0[0];
          s1[i] = s1[0];
          s2[i] = s2[0];
          sbest[i] = sbest[0];
        }
        const double scanned =
            kernels.scan_leaf(x0, x1, x2, leaf.begin, leaf.end, s0, s1, s2, count, sbest);
        for (uint32_t i = 0; i < count; ++i) best[active[i]] = sbest[i];
        bound = std::max(others, scanned);
      };
      tree.WalkForBox(lo, hi, 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]),
                      bound, visit_leaf);
      kernels.scatter_roots(best, m, tree.original.data() + begin, roots);
    }
  }
  // Summed by the points' indices in points(), whatever the tree: the result does not depend on
  // the leaf size or the kernels, and equals MeanNearestDistanceBruteForce bit for bit.
  return SumInEightLanes(roots, points_.size()) / static_cast<double>(points_.size());
}

double MeanNearestDistanceBruteForce(std::span<const Eigen::Vector3d> points,
                                     const Rigid3& a_from_b) {
  // Written out in the operations of the index's kernels (model_index_kernels.h: the rows of
  // R p + t left to right, the squared distance as (d0 d0 + d1 d1) + d2 d2) and summed as the
  // index sums (SumInEightLanes), so the two agree bit for bit.
  const Eigen::Matrix3d& r = a_from_b.rotation;
  const Eigen::Vector3d& t = a_from_b.translation;
  std::vector<double> roots;
  roots.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    double x[3];
    for (int i = 0; i < 3; ++i) x[i] = r(i, 0) * p.x() + r(i, 1) * p.y() + r(i, 2) * p.z() + t(i);
    double best = std::numeric_limits<double>::max();
    for (const Eigen::Vector3d& q : points) {
      const double d0 = q.x() - x[0], d1 = q.y() - x[1], d2 = q.z() - x[2];
      best = std::min(best, d0 * d0 + d1 * d1 + d2 * d2);
    }
    roots.push_back(std::sqrt(best));
  }
  return SumInEightLanes(roots.data(), roots.size()) / static_cast<double>(points.size());
}

}  // namespace posebench
