// The camera-frame ADD-S for rotations as stored, MeanNearestDistance(gt, est) (docs/metrics.md,
// "ADD-S with rotations as stored"): the certified model-frame search for rotations orthonormal
// only to a tolerance (float32 matrices; its kernels in model_index_kernels*.cc), the exact
// one-query search behind it (SearchCamera), and the camera-frame brute force they are tested
// against. The walks come from model_index_search.h.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/LU>

#include "metrics/model_index.h"
#include "metrics/model_index_kernels.h"
#include "metrics/model_index_search.h"
#include "metrics/model_index_tree.h"

namespace posebench {

using model_index_internal::Node;
using model_index_internal::Scratch;
using model_index_internal::SumInEightLanes;
using model_index_internal::ThreadScratch;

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

void ModelIndex::Tree::NearestCertified(const double r[12], double wa, double wb,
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
    kernels->flat_pass_second(flat, xx.data(), positions.data(), r, flat_scratch, wa, wb, tag, cam,
                              roots);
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
      w[k] = wa * w[k] + wb;
      bound = std::max(bound, w[k]);
      b1[k] = b2[k] = std::numeric_limits<double>::infinity();
    }
    const auto visit_leaf = [&](const Node& leaf) {
      double others = 0.0;
      const uint32_t count =
          kernels->filter(leaf.lo, leaf.hi, q0, q1, q2, w, m4, s0, s1, s2, sw, active, &others);
      if (count == 0) return;
      const double scanned = kernels->scan_second(x0.data(), x1.data(), x2.data(), xx.data(),
                                                  positions.data(), leaf.begin, leaf.end, s0, s1,
                                                  s2, active, count, b1, b2, w, wa, wb, tag);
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
    // The kernels compare squared distances with W(b) = wa b + wb, no square root: since
    // 2 rho mu sqrt(b) <= eps rho^2 b + mu^2 / eps for every eps > 0,
    //   (rho sqrt(b) + mu)^2 <= rho^2 (1 + eps) b + mu^2 (1 + 1 / eps),
    // with eps = 1e-7 (the radius widened by 5e-8 relative more, plus sqrt(1e7) mu, some 3e-8
    // scale: far below the distances, so hardly a query more left uncertified). The factor
    // 1 + 1e-12 covers the rounding of wa, wb and of W itself (every term is non-negative), and
    // the smallest normal double an underflow of mu^2.
    // The vector kernels compute a squared distance as (|x|^2 + |q|^2) - 2 x.q
    // (model_index_kernels.h), off by at most 13 u (X^2 + Q^2), u = 2^-53, X = the model's radius,
    // Q a bound on every query's norm: nu = 2^-47 (X^2 + Q^2) is four times that. A threshold wa b
    // + wb + (wa + 1) nu then holds for the exact distances: the nearest's is at most b + nu, every
    // other point's at least its computed one minus nu.
    constexpr double kEps = 1e-7;
    const double wa = rho * rho * (1.0 + kEps) * (1.0 + 1e-12);
    const double q_bound = (a.norm() * tree.radius + b.norm()) * (1.0 + 1e-12);
    const double nu = std::ldexp(tree.radius * tree.radius + q_bound * q_bound, -47);
    const double wb = (mu * mu * (1.0 + 1.0 / kEps) + (wa + 1.0) * nu) * (1.0 + 1e-12) +
                      std::numeric_limits<double>::min();
    tree.NearestCertified(composed, wa, wb, cam, roots.data());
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

}  // namespace posebench
