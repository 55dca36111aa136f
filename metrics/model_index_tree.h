// Internal to metrics/: the KD-tree behind ModelIndex (metrics/model_index.h), shared by its
// build (model_index.cc: Create, Tree::Build) and its queries (model_index_queries.cc: the
// nearest-neighbour search, the model-frame ADD-S and the point errors; model_index_certified.cc:
// the camera-frame ADD-S; the walks they share in model_index_search.h). Included by no other
// module: the tree stays hidden behind ModelIndex.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "metrics/model_index.h"
#include "metrics/model_index_kernels.h"

namespace posebench {
namespace model_index_internal {

// One node of the tree, one cache line: the tight bounding box of its points, their range in
// leaf order, and the second child (the first child is the next node; 0 marks a leaf).
struct Node {
  double lo[3];
  double hi[3];
  uint32_t begin;
  uint32_t end;
  uint32_t second;
  uint32_t unused = 0;
};

// Each split halves the node's leaves (rounded up), so the tree has depth <= ceil(log2(n)) + 1
// and the search stack holds at most one entry per level.
constexpr int kMaxDepth = 64;

// Up to this many leaves, MeanNearestDistance finds the leaves a bucket of queries must visit
// with one vectorised pass over every leaf's box instead of walking the tree
// (docs/performance.md, "Fourth pass on issue 12"); above it, the pass would cost more than the
// walk it replaces.
constexpr size_t kFlatLeaves = 256;

}  // namespace model_index_internal

// A KD-tree written for this query instead of nanoflann, because it lets MeanNearestDistance
// batch the queries of a leaf (a per-query seeded nanoflann search reached only 1.8-2.1x the
// tree rebuilt per pose, this one 5.6x; docs/performance.md). Points are stored as three coordinate
// arrays in leaf order so a leaf is one contiguous run; every node keeps its tight bounding box.
struct ModelIndex::Tree {
  using Node = model_index_internal::Node;

  std::vector<Node> nodes;
  std::vector<double> p0, p1, p2;  // the points in the order of points(), three more (zero)
  std::vector<double> x0, x1, x2;  // the points in leaf order
  std::vector<uint32_t> original;  // leaf order -> index into points()
  std::vector<uint32_t> leaves;    // the leaf nodes, in leaf order
  uint32_t max_leaf_points = 0;
  // For the flat pass of MeanNearestDistance: where each leaf starts in leaf order (the leaves
  // tile the points in order, so leaf l is [leaf_start[l], leaf_start[l + 1]); one more entry,
  // the point count) and the leaves' boxes as coordinate arrays (leaf order, padded to a
  // multiple of 4 with empty boxes); empty when the tree has more than kFlatLeaves leaves (the
  // walk is used then).
  std::vector<uint32_t> leaf_start;
  std::vector<double> leaf_lo0, leaf_lo1, leaf_lo2, leaf_hi0, leaf_hi1, leaf_hi2;
  const model_index_kernels::Kernels* kernels = nullptr;
  double radius = 0.0;  // the largest norm of a point (the model's bounding radius)
  // For the certified search (model_index_kernels.h, ScanSecondFn): positions[j] = j (leaf
  // order, eight more entries), and the tag mask 2^k - 1: 0xFFFF up to 65 536 points (one 16-bit
  // blend in the AVX2 kernels), else the least covering every position.
  std::vector<uint64_t> positions;
  // |x_j|^2 in leaf order (eight more entries, 0), for the vector kernels' expanded distances.
  std::vector<double> xx;
  uint64_t tag = 1;
  int points_per_leaf = 0;  // ModelIndexOptions.leaf_size, or the one chosen for 0

  // Builds the node of order[begin, end) and its subtree (model_index.cc); returns its index.
  uint32_t Build(const std::vector<Eigen::Vector3d>& points, std::vector<uint32_t>& order,
                 uint32_t begin, uint32_t end, int leaf_size, int depth);

  // The searches (the walks in model_index_search.h, Search in model_index_queries.cc, the rest
  // in model_index_certified.cc).
  template <typename VisitLeaf>
  void Walk(double q0, double q1, double q2, const double& bound, VisitLeaf&& visit_leaf) const;
  template <typename VisitLeaf>
  void WalkForBox(const double lo[3], const double hi[3], double c0, double c1, double c2,
                  const double& bound, VisitLeaf&& visit_leaf) const;
  void Search(double q0, double q1, double q2, uint32_t& best, double& best_dist2) const;
  void SearchCamera(const Eigen::Vector3d& y, const Eigen::Vector3d& g,
                    const std::vector<Eigen::Vector3d>& moved, double inv_sigma_min, double margin,
                    double& best_dist2) const;
  // The certified search (model_index_kernels.h, ScanSecondFn and FlatPassSecondFn): for every
  // point i of points() moved by r (row-major R, then t), roots[i] = its camera-frame distance
  // (cam = R_g, t_g, R_e, t_e) to the only point that can be its nearest, or -1 when that is
  // not certified.
  void NearestCertified(const double r[12], double wa, double wb, const double cam[24],
                        double* roots) const;
  // The relative change of a squared distance by its tag: below 2^-52 (tag + 1).
  double TagError() const;
};

}  // namespace posebench
