// The index's queries: the tree's walks and searches, MeanNearestDistance (ADD-S, model or
// camera frame), SumPointErrors (ADD and the projection error), Nearest, and the brute-force
// references they are tested against. The build is in model_index.cc.
#include "metrics/model_index.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/LU>

#include "core/error.h"
#include "metrics/model_index_kernels.h"
#include "metrics/model_index_tree.h"

namespace posebench {
namespace {

using model_index_internal::kMaxDepth;
using model_index_internal::Node;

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
Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// The sum of v[0..n) in the order both MeanNearestDistance and MeanNearestDistanceBruteForce
// use: eight running sums (v[i] into sum i mod 8, in increasing i), combined as
// ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)). Eight independent additions a step instead
// of one long chain (docs/performance.md, "Sixth pass on issue 12").
double SumInEightLanes(const double* v, size_t n) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (size_t k = 0; k < 8; ++k) s[k] += v[i + k];
  }
  for (size_t k = 0; i < n; ++i, ++k) s[k] += v[i];
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

}  // namespace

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
  Entry stack[kMaxDepth];
  int size = 0;
  stack[size++] = {0, BoxBoxDist2(nodes[0], lo, hi)};
  while (size > 0) {
    const Entry entry = stack[--size];
    if (entry.dist2 >= bound) continue;
    uint32_t n = entry.node;
    bool reached_leaf = true;
    while (nodes[n].second != 0) {
      uint32_t near = n + 1;
      uint32_t far = nodes[n].second;
      double near_dist2 = BoxBoxDist2(nodes[near], lo, hi);
      double far_dist2 = BoxBoxDist2(nodes[far], lo, hi);
      if (far_dist2 < near_dist2 ||
          (far_dist2 == near_dist2 &&
           BoxDist2(nodes[far], c0, c1, c2) < BoxDist2(nodes[near], c0, c1, c2))) {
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

// The camera-frame nearest distance for rotations as stored (see
// ModelIndex::MeanNearestDistance(gt, est)): the query is y (model frame, the true inverse of
// the estimate applied to g), the candidates `moved` (leaf order) are the model points moved
// by the estimate, and a node is skipped when its box distance to y is at least
// limit(best_dist2) = (sqrt(best_dist2) * inv_sigma_min + margin)^2: then every point q in it
// has ||R_e (q - y)|| >= sigma_min * ||q - y|| >= the best camera-frame distance found.
void ModelIndex::Tree::SearchCamera(const Eigen::Vector3d& y, const Eigen::Vector3d& g,
                                    const std::vector<Eigen::Vector3d>& moved, double inv_sigma_min,
                                    double margin, double& best_dist2) const {
  const auto limit = [&](double dist2) {
    const double r = std::sqrt(dist2) * inv_sigma_min + margin;
    return r * r;
  };
  double bound = limit(best_dist2);
  Walk(y.x(), y.y(), y.z(), bound, [&](const Node& leaf) {
    for (uint32_t j = leaf.begin; j < leaf.end; ++j) {
      const double dist2 = (g - moved[j]).squaredNorm();
      if (dist2 < best_dist2) {
        best_dist2 = dist2;
        bound = limit(best_dist2);
      }
    }
  });
}

namespace {

// FlatPassSecondFn's camera-frame distance from p = (p0, p1, p2) moved by the ground truth to
// q = (q0, q1, q2) moved by the estimate (cam = R_g, t_g, R_e, t_e, rotations row-major), in the
// operations the header names (the bits of MeanNearestDistanceCameraBruteForce's Eigen formulas).
double CameraRoot(const double cam[24], double p0, double p1, double p2, double q0, double q1,
                  double q2) {
  const auto row = [](const double* m, int i, double x, double y, double z) {
    const double a0 = m[3 * i] * x, a1 = m[3 * i + 1] * y, a2 = m[3 * i + 2] * z;
    return (i == 2 ? a0 + (a1 + a2) : (a0 + a1) + a2) + m[9 + i];
  };
  const double d0 = row(cam, 0, p0, p1, p2) - row(cam + 12, 0, q0, q1, q2);
  const double d1 = row(cam, 1, p0, p1, p2) - row(cam + 12, 1, q0, q1, q2);
  const double d2 = row(cam, 2, p0, p1, p2) - row(cam + 12, 2, q0, q1, q2);
  return std::sqrt((d0 * d0 + d1 * d1) + d2 * d2);
}

}  // namespace

void ModelIndex::Tree::NearestCertified(const double r[12], double rho, double mu,
                                        const double cam[24], double* roots) const {
  const size_t stride = (max_leaf_points + 3) & ~size_t{3};
  Scratch& scratch = ThreadScratch();
  scratch.buffer.resize(10 * stride);
  scratch.active.resize(stride);
  uint32_t* active = scratch.active.data();
  if (kernels->flat_pass_second != nullptr && !leaf_start.empty()) {
    const auto padded = static_cast<uint32_t>(leaf_lo0.size());
    scratch.leaf_dist2.resize(padded);
    scratch.leaf_keys.resize(padded);
    scratch.keys.resize(padded);
    scratch.sorted.resize(padded);
    const model_index_kernels::FlatTree flat{x0.data(),       x1.data(),
                                             x2.data(),       leaf_start.data(),
                                             leaf_lo0.data(), leaf_lo1.data(),
                                             leaf_lo2.data(), leaf_hi0.data(),
                                             leaf_hi1.data(), leaf_hi2.data(),
                                             original.data(), static_cast<uint32_t>(leaves.size()),
                                             padded,          static_cast<uint32_t>(stride)};
    const model_index_kernels::FlatScratch flat_scratch{
        scratch.buffer.data(),     active,
        scratch.leaf_dist2.data(), scratch.leaf_keys.data(),
        scratch.keys.data(),       scratch.sorted.data()};
    kernels->flat_pass_second(flat, positions.data(), r, flat_scratch, rho, mu, tag, cam, roots);
    return;
  }
  // The walk, as MeanNearestDistance's: one leaf of queries at a time, each query's threshold w
  // in place of its best.
  double* q0 = scratch.buffer.data();
  double* q1 = q0 + stride;
  double* q2 = q1 + stride;
  double* w = q2 + stride;
  double* s0 = w + stride;
  double* s1 = s0 + stride;
  double* s2 = s1 + stride;
  double* sw = s2 + stride;
  double* b1 = sw + stride;
  double* b2 = b1 + stride;
  for (const uint32_t query_leaf : leaves) {
    const uint32_t begin = nodes[query_leaf].begin;
    const uint32_t m = nodes[query_leaf].end - begin;
    const uint32_t m4 = (m + 3) & ~uint32_t{3};
    double lo[3], hi[3];
    kernels->move_leaf(x0.data(), x1.data(), x2.data(), begin, m, r, q0, q1, q2, w, lo, hi);
    double bound = 0.0;
    for (uint32_t k = 0; k < m; ++k) {
      const double reach = rho * std::sqrt(w[k]) + mu;
      w[k] = reach * reach;
      bound = std::max(bound, w[k]);
      b1[k] = b2[k] = std::numeric_limits<double>::infinity();
    }
    const auto visit_leaf = [&](const Node& leaf) {
      double others = 0.0;
      const uint32_t count =
          kernels->filter(leaf.lo, leaf.hi, q0, q1, q2, w, m4, s0, s1, s2, sw, active, &others);
      if (count == 0) return;
      const double scanned =
          kernels->scan_second(x0.data(), x1.data(), x2.data(), positions.data(), leaf.begin,
                               leaf.end, s0, s1, s2, active, count, b1, b2, w, rho, mu, tag);
      bound = std::max(others, scanned);
    };
    WalkForBox(lo, hi, 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]), bound,
               visit_leaf);
    for (uint32_t k = 0; k < m; ++k) {
      const size_t j = std::bit_cast<uint64_t>(b1[k]) & tag;
      const uint32_t i = begin + k;
      roots[original[i]] =
          b2[k] >= w[k] ? CameraRoot(cam, x0[i], x1[i], x2[i], x0[j], x1[j], x2[j]) : -1.0;
    }
  }
}

double ModelIndex::Tree::TagError() const {
  return std::ldexp(static_cast<double>(tag) + 1.0, -52);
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

double ModelIndex::MeanNearestDistance(const Rigid3& cam_from_model_gt,
                                       const Rigid3& cam_from_model_est) const {
  const Eigen::Matrix3d& r = cam_from_model_est.rotation;
  const Eigen::Vector3d& t = cam_from_model_est.translation;
  const Eigen::Matrix3d e = r.transpose() * r - Eigen::Matrix3d::Identity();
  if (e.cwiseAbs().maxCoeff() <= kOrthonormalAtRounding) {
    return MeanNearestDistance(cam_from_model_est.Inverse() * cam_from_model_gt);
  }
  const Tree& tree = *tree_;
  // The singular values of R are the square roots of the eigenvalues of R^T R = I + E, which are
  // within ||E||_2 <= ||E||_F of 1; the factors cover the rounding of E and of the bound. A
  // matrix farther off (||E||_F >= 0.5: the loaders reject it) or singular is not searched with
  // this bound: the plain brute force, exact too.
  const double e_norm = e.norm() * (1.0 + 1e-12) + 1e-15;
  const Eigen::Matrix3d r_inverse = r.inverse();
  if (!(e_norm < 0.5) || !r_inverse.allFinite()) {
    return MeanNearestDistanceCameraBruteForce(points_, cam_from_model_gt, cam_from_model_est);
  }
  const double inv_sigma_min = (1.0 + 1e-12) / std::sqrt(1.0 - e_norm);
  const size_t n = points_.size();
  std::vector<Eigen::Vector3d> moved;  // leaf order, built for the first exact search
  // The exact search of one query: the tree walked in the model frame with the bound
  // ||R_e (q - y)|| >= sigma_min ||q - y||, every point reached measured in the camera frame.
  const auto search_camera = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& g) {
    if (moved.empty()) {
      moved.resize(n);
      for (size_t j = 0; j < n; ++j) moved[j] = r * points_[tree.original[j]] + t;
    }
    const Eigen::Vector3d y = r_inverse * (g - t);
    // y carries the rounding of g - t and of R^-1 (a few ulp of |g| + |t|, times the condition
    // number of R, below 1.8 here): 1e-12 relative is far above it.
    const double margin = 1e-12 * (g.norm() + t.norm()) + std::numeric_limits<double>::min();
    // Seed: the point itself moved by the estimate, a real candidate.
    double best_dist2 = (g - (r * p + t)).squaredNorm();
    tree.SearchCamera(y, g, moved, inv_sigma_min, margin, best_dist2);
    return best_dist2;
  };
  const Rigid3& gt = cam_from_model_gt;
  if (e_norm <= kCertifiedSearchLimit) {
    // Orthonormal to a tolerance (float32 matrices): the model-frame search of the fast path with
    // y = R_e^-1 (g - t_e) (composed: R_e^-1 R_g p + R_e^-1 (t_g - t_e)), every threshold
    // widened so that it keeps every point that can be the camera-frame nearest. A point q can
    // be nearer than the model-frame nearest q1 in the camera frame only if
    //   sigma_min (||q - y|| - eta) - delta <= sigma_max (||q1 - y|| + eta) + delta,
    // eta the rounding of y, delta that of a camera-frame distance: ||q - y|| <= rho ||q1 - y||
    // + mu, rho = sigma_max / sigma_min (slack for the rounding of the squared distances and
    // for their tags: model_index_kernels.h), mu covering eta and delta. Where q1 is the only point
    // so close (b2 >= w: the kernels' header), it is measured exactly in the camera frame; any
    // other query is searched exactly.
    const Eigen::Matrix3d a = r_inverse * gt.rotation;
    const Eigen::Vector3d b = r_inverse * (gt.translation - t);
    const double composed[12] = {a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2),
                                 a(2, 0), a(2, 1), a(2, 2), b.x(),   b.y(),   b.z()};
    const double rho =
        std::sqrt((1.0 + e_norm) / (1.0 - e_norm)) * (1.0 + 1e-10 + 4.0 * tree.TagError());
    // Every coordinate in play is below scale in magnitude; eta and delta are a few ulp of it
    // (below 1e-14 scale): 1e-11 scale is far above them, and far below the distances.
    const double scale = (1.0 + r_inverse.norm()) *
                             (gt.rotation.norm() * tree.radius + gt.translation.norm() + t.norm()) +
                         r.norm() * tree.radius;
    const double mu = 1e-11 * scale + std::numeric_limits<double>::min();
    double cam[24];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        cam[3 * i + j] = gt.rotation(i, j);
        cam[12 + 3 * i + j] = r(i, j);
      }
      cam[9 + i] = gt.translation(i);
      cam[21 + i] = t(i);
    }
    std::vector<double>& roots = ThreadScratch().certified;
    roots.resize(n);
    tree.NearestCertified(composed, rho, mu, cam, roots.data());
    // The uncertified queries searched exactly; summed as the brute force sums.
    for (size_t i = 0; i < n; ++i) {
      if (roots[i] < 0.0) {
        const Eigen::Vector3d& p = points_[i];
        roots[i] = std::sqrt(search_camera(p, gt.rotation * p + gt.translation));
      }
    }
    return SumInEightLanes(roots.data(), n) / static_cast<double>(n);
  }
  std::vector<double>& roots = ThreadScratch().certified;
  roots.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = points_[i];
    roots[i] = std::sqrt(search_camera(p, gt.rotation * p + gt.translation));
  }
  return SumInEightLanes(roots.data(), n) / static_cast<double>(n);
}

double MeanNearestDistanceCameraBruteForce(std::span<const Eigen::Vector3d> points,
                                           const Rigid3& cam_from_model_gt,
                                           const Rigid3& cam_from_model_est) {
  std::vector<Eigen::Vector3d> moved;
  moved.reserve(points.size());
  for (const Eigen::Vector3d& q : points) {
    moved.push_back(cam_from_model_est.rotation * q + cam_from_model_est.translation);
  }
  std::vector<double> roots;
  roots.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d g = cam_from_model_gt.rotation * p + cam_from_model_gt.translation;
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& m : moved) best = std::min(best, (g - m).squaredNorm());
    roots.push_back(std::sqrt(best));
  }
  // Summed as MeanNearestDistanceBruteForce sums (SumInEightLanes).
  return SumInEightLanes(roots.data(), roots.size()) / static_cast<double>(points.size());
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
