// Internal to metrics/: what the two query files of ModelIndex share, model_index_queries.cc (the
// model-frame ADD-S, the point errors, Nearest) and model_index_certified.cc (the camera-frame
// ADD-S for rotations as stored, with the certified search): the tree's walks, the per-thread
// working arrays and the order of the final sum. Included by no other file.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "metrics/model_index_tree.h"

namespace posebench {
namespace model_index_internal {

// Squared distance from x to the node's box: a lower bound of the squared distance from x to
// every point inside, 0 when x is inside.
inline double BoxDist2(const Node& node, double x0, double x1, double x2) {
  const double d0 = std::max(0.0, std::max(node.lo[0] - x0, x0 - node.hi[0]));
  const double d1 = std::max(0.0, std::max(node.lo[1] - x1, x1 - node.hi[1]));
  const double d2 = std::max(0.0, std::max(node.lo[2] - x2, x2 - node.hi[2]));
  return d0 * d0 + d1 * d1 + d2 * d2;
}

// Squared distance between two boxes: a lower bound for every pair of points, one in each.
inline double BoxBoxDist2(const Node& node, const double lo[3], const double hi[3]) {
  const double d0 = std::max(0.0, std::max(node.lo[0] - hi[0], lo[0] - node.hi[0]));
  const double d1 = std::max(0.0, std::max(node.lo[1] - hi[1], lo[1] - node.hi[1]));
  const double d2 = std::max(0.0, std::max(node.lo[2] - hi[2], lo[2] - node.hi[2]));
  return d0 * d0 + d1 * d1 + d2 * d2;
}

// MeanNearestDistance's working arrays, kept per thread between calls (no allocation per pose).
struct Scratch {
  std::vector<double> buffer;
  std::vector<uint32_t> active;
  std::vector<double> leaf_dist2;
  std::vector<uint64_t> leaf_keys, keys, sorted;
  std::vector<double> roots;
  std::vector<double> certified;  // NearestCertified's output
};
Scratch& ThreadScratch();

// The sum of v[0..n) in the order every MeanNearestDistance and both brute-force references
// use: eight running sums (v[i] into sum i mod 8, in increasing i), combined as
// ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)). Eight independent additions a step instead
// of one long chain (docs/performance.md, "Sixth pass on issue 12").
double SumInEightLanes(const double* v, size_t n);

}  // namespace model_index_internal

// The walk both searches share: WalkForBox (below) for the point (q0, q1, q2) as a box of its
// own (the same distances, so the same order: children nearest first, a node skipped when its
// box distance is at least `bound`, which visit_leaf(leaf) may lower).
template <typename VisitLeaf>
void ModelIndex::Tree::Walk(double q0, double q1, double q2, const double& bound,
                            VisitLeaf&& visit_leaf) const {
  const double q[3] = {q0, q1, q2};
  WalkForBox(q, q, q0, q1, q2, bound, visit_leaf);
}

// The walk MeanNearestDistance shares between a leaf's queries: a node skipped when the
// distance between its box and the queries' box [lo, hi] is at least `bound`, which
// visit_leaf(leaf) may lower (read again after every leaf); children nearer to the queries'
// centre c first (box distances often tie at 0: finding good candidates early tightens the
// bounds sooner).
template <typename VisitLeaf>
void ModelIndex::Tree::WalkForBox(const double lo[3], const double hi[3], double c0, double c1,
                                  double c2, const double& bound, VisitLeaf&& visit_leaf) const {
  struct Entry {
    uint32_t node;
    double dist2;
  };
  Entry stack[model_index_internal::kMaxDepth];
  int size = 0;
  stack[size++] = {0, model_index_internal::BoxBoxDist2(nodes[0], lo, hi)};
  while (size > 0) {
    const Entry entry = stack[--size];
    if (entry.dist2 >= bound) continue;
    uint32_t n = entry.node;
    bool reached_leaf = true;
    while (nodes[n].second != 0) {
      uint32_t near = n + 1;
      uint32_t far = nodes[n].second;
      double near_dist2 = model_index_internal::BoxBoxDist2(nodes[near], lo, hi);
      double far_dist2 = model_index_internal::BoxBoxDist2(nodes[far], lo, hi);
      if (far_dist2 < near_dist2 || (far_dist2 == near_dist2 &&
                                     model_index_internal::BoxDist2(nodes[far], c0, c1, c2) <
                                         model_index_internal::BoxDist2(nodes[near], c0, c1, c2))) {
        std::swap(near, far);
        std::swap(near_dist2, far_dist2);
      }
      if (far_dist2 < bound) stack[size++] = {far, far_dist2};
      if (near_dist2 >= bound) {
        reached_leaf = false;
        break;
      }
      n = near;
    }
    if (reached_leaf) visit_leaf(nodes[n]);
  }
}

}  // namespace posebench
