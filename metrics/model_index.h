// A model's points with an exact nearest-neighbour index (a KD-tree), built once in the model
// frame (never per pose). The tree is private to metrics/ (model_index_tree.h; built in
// model_index.cc, queried in model_index_queries.cc and, for rotations as stored,
// model_index_certified.cc), like Open3D's KDTreeFlann hides its
// library; docs/performance.md ("ADD-S engine") explains its design and measured speed.
//
// Thread safety: construction is not thread-safe; all const queries are (they only read the
// tree), so one ModelIndex serves every thread of an evaluation. Results do not depend on the
// thread count: each call is sequential and deterministic.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"

namespace posebench {

// Which kernels MeanNearestDistance and SumPointErrors run (docs/performance.md, "AVX2 kernels"
// and "Fifth pass on issue 12"). All give the same bits; kAuto takes the widest the CPU runs
// (AVX-512, else AVX2 with FMA, else the portable ones), unless the environment variable
// POSEBENCH_SIMD=sse2 forces the portable path or POSEBENCH_SIMD=avx2 caps it at AVX2 (read
// once per process).
enum class SimdPath { kAuto, kPortable, kAvx2, kAvx512 };

struct ModelIndexOptions {
  // Points per KD-tree leaf: the splits fall at multiples of it, so every leaf but one holds
  // exactly leaf_size points. MeanNearestDistance also batches its queries by leaf. 0 chooses
  // by the model's size: 40 (five vectors of eight doubles) up to 10 240 points, 64 above (see
  // docs/performance.md for the measured effect).
  int leaf_size = 0;
  // kAvx2 on a CPU without AVX2/FMA, kAvx512 on one without AVX-512 (F and VL) fail Check().
  SimdPath simd = SimdPath::kAuto;
  bool Check(std::string* error) const;
};

// Whether this CPU and build can run the AVX2 kernels; the AVX-512 ones.
bool SimdAvx2Supported();
bool SimdAvx512Supported();

// Rotations whose R^T R - I has no entry above this (a few ulp) are orthonormal to rounding.
inline constexpr double kOrthonormalAtRounding = 1e-14;
// Rotations whose R^T R - I has a Frobenius norm up to this (float32 matrices: about 1e-7)
// take the certified model-frame search in MeanNearestDistance(gt, est); farther ones the
// camera-frame walk (both exact).
inline constexpr double kCertifiedSearchLimit = 1e-2;

class ModelIndex {
 public:
  // `points_in_model` must be non-empty and finite (POSEBENCH_CHECK; loaders validate files).
  static std::unique_ptr<ModelIndex> Create(std::vector<Eigen::Vector3d> points_in_model,
                                            const ModelIndexOptions& options = {});
  ~ModelIndex();
  ModelIndex(const ModelIndex&) = delete;
  ModelIndex& operator=(const ModelIndex&) = delete;

  // The points in the order given to Create().
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  size_t size() const { return points_.size(); }

  // Exact mean over model points p of min_q ||a_from_b * p - q|| (q over the model points).
  // With a_from_b = est^-1 * gt this is ADD-S:
  //   min_q ||(R_g p + t_g) - (R_e q + t_e)|| = min_q ||R_e^T (R_g p + t_g - t_e) - q||.
  double MeanNearestDistance(const Rigid3& a_from_b) const;

  // ADD-S in the camera frame with the estimate's rotation AS STORED, as the YCB-Video toolbox
  // and bop_toolkit compute it: mean over model points p of
  //   min_q ||(R_g p + t_g) - (R_e q + t_e)||,
  // for any invertible R_e (not only an orthonormal one). When R_e is orthonormal to rounding
  // (max abs entry of R_e^T R_e - I <= kOrthonormalAtRounding: quaternion estimates, the nearest
  // rotation) this is MeanNearestDistance(est.Inverse() * gt), bit for bit. Otherwise each query
  // g = R_g p + t_g is mapped into the model frame with the true inverse, y = R_e^-1 (g - t_e).
  // When ||R_e^T R_e - I||_F <= kCertifiedSearchLimit (float32 matrices) the fast path's kernels
  // search there for the nearest point and the second nearest, with radii widened by the
  // matrix's deviation (sigma_max / sigma_min of R_e) so that they keep every point that can be
  // the camera-frame nearest; a query whose nearest is the only such point is measured exactly in
  // the camera frame, any other is searched as follows. Farther off, the tree is searched with the
  // bound ||R_e (q - y)|| >= sigma_min ||q - y||: a node is skipped only when every point in it
  // is provably farther, in the camera frame, than the best found; every point reached is
  // measured exactly in the camera frame. Either way the result is
  // MeanNearestDistanceCameraBruteForce's, bit for bit (docs/metrics.md, "ADD-S with rotations
  // as stored").
  double MeanNearestDistance(const Rigid3& cam_from_model_gt,
                             const Rigid3& cam_from_model_est) const;

  // For ComputePoseErrors (ADD and the projection error, one transform of each point by each
  // pose): the sums over points(), in order, of ||E p - G p|| and of the pixel distance between
  // the projections of E p and G p with `camera` (fx x / z + cx, fy y / z + cy; inf or NaN for
  // a point at z = 0). Computed with the same kernels as MeanNearestDistance (the same bits on
  // every path).
  void SumPointErrors(const Rigid3& est, const Rigid3& gt, const Intrinsics& camera,
                      double* add_sum, double* proj_sum) const;

  // Index of the model point nearest to `x` and the squared distance to it (dist2).
  std::pair<size_t, double> Nearest(const Eigen::Vector3d& x) const;

  // The kernels MeanNearestDistance runs: "avx512", "avx2", "sse2" or "scalar".
  const char* simd_path() const;
  // The tree's points per leaf (ModelIndexOptions.leaf_size, or the one chosen for 0).
  int leaf_size() const;

 private:
  ModelIndex() = default;
  struct Tree;
  std::vector<Eigen::Vector3d> points_;
  std::unique_ptr<Tree> tree_;
};

// Reference implementation for tests and benchmarks: the same quantity by brute force, O(n^2),
// in the same operations and summation order as ModelIndex::MeanNearestDistance, so the two give
// the same bits.
double MeanNearestDistanceBruteForce(std::span<const Eigen::Vector3d> points,
                                     const Rigid3& a_from_b);

// Reference for the camera-frame ADD-S (rotation as stored), computed plainly as the toolbox
// does: mean over p of min_q ||(R_g p + t_g) - (R_e q + t_e)||, O(n^2), with Eigen's formulas
// for each distance and the sum of the per-point minima in MeanNearestDistanceBruteForce's
// order; MeanNearestDistance(gt, est) gives its bits for a rotation not orthonormal to rounding.
double MeanNearestDistanceCameraBruteForce(std::span<const Eigen::Vector3d> points,
                                           const Rigid3& cam_from_model_gt,
                                           const Rigid3& cam_from_model_est);

}  // namespace posebench
