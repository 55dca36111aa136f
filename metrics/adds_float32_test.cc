// ADD-S with rotations orthonormal only to a tolerance (ModelIndex::MeanNearestDistance(gt, est)
// through the certified model-frame search, kCertifiedSearchLimit): float32-rounded rotation
// matrices (what a PyTorch model outputs) and matrices 1e-7, 1e-5 and 1e-3 off orthonormal give
// exactly, bit for bit, MeanNearestDistanceCameraBruteForce (the matrix as given, in double), on
// real models and on near-ties built so that the model-frame nearest point is not the
// camera-frame one. Named ModelIndex.* so metrics_test_simd_sse2 and _avx2 run them with the
// portable and the AVX2 kernels as well (the default runs the widest the CPU has).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "loaders/models/point_set.h"
#include "metrics/model_index.h"
#include "metrics/model_index_kernels.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

constexpr const char* kModels[] = {"002_master_chef_can", "011_banana", "024_bowl", "037_scissors",
                                   "061_foam_brick"};

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng, double angle_max_rad) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  return Eigen::AngleAxisd(angle_max_rad * 0.5 * (unit(rng) + 1.0), axis).toRotationMatrix();
}

double FrobeniusOff(const Eigen::Matrix3d& r) {
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
}

// The matrix with every entry rounded to float32, as a float32 network output read as double.
Eigen::Matrix3d Float32(const Eigen::Matrix3d& r) { return r.cast<float>().cast<double>(); }

// R (I + A), A random, scaled so that ||R^T R - I||_F is about `off`.
Eigen::Matrix3d OffBy(std::mt19937_64& rng, const Eigen::Matrix3d& r, double off) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix3d a;
  for (Eigen::Index i = 0; i < 9; ++i) a(i / 3, i % 3) = unit(rng);
  Eigen::Matrix3d m = r * (Eigen::Matrix3d::Identity() + a);
  for (int i = 0; i < 4; ++i) {  // the offset is not linear in the scale: iterate
    a *= off / FrobeniusOff(m);
    m = r * (Eigen::Matrix3d::Identity() + a);
  }
  return m;
}

// Per query: the camera-frame distance to the model-frame nearest point (y = R_e^-1 (g - t_e)),
// what a search that trusts the model frame without widening would give; its mean.
double ModelFrameArgminMean(const std::vector<Eigen::Vector3d>& points, const Rigid3& gt,
                            const Rigid3& est) {
  const Eigen::Matrix3d inverse = est.rotation.inverse();
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d g = gt.rotation * p + gt.translation;
    const Eigen::Vector3d y = inverse * (g - est.translation);
    size_t best = 0;
    for (size_t j = 1; j < points.size(); ++j) {
      if ((points[j] - y).squaredNorm() < (points[best] - y).squaredNorm()) best = j;
    }
    const Eigen::Vector3d m = est.rotation * points[best] + est.translation;
    sum += (g - m).norm();
  }
  return sum / static_cast<double>(points.size());
}

std::vector<std::unique_ptr<ModelIndex>> Indexes(const std::vector<Eigen::Vector3d>& points) {
  std::vector<std::unique_ptr<ModelIndex>> indexes;
  for (int leaf_size : {0, 1, 7, 64}) {  // 0: the flat pass on small models; 1: the walk
    indexes.push_back(ModelIndex::Create(points, {.leaf_size = leaf_size}));
  }
  return indexes;
}

TEST(ModelIndex, AddsFloat32MatricesEqualCameraFrameBruteForceBitForBit) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937_64 rng(1717);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int cases = 0;
  for (const char* name : kModels) {
    const auto points = ReadPointsXyz(*dir + "/models/" + name + "/points.xyz");
    const auto indexes = Indexes(points);
    // float32-rounded rotations, then 1e-7, 1e-5 and 1e-3 off orthonormal (Frobenius).
    for (double off : {0.0, 1e-7, 1e-5, 1e-3}) {
      for (bool near_gt : {true, false}) {
        Rigid3 gt, est;
        gt.rotation = RandomRotation(rng, M_PI);
        gt.translation = Eigen::Vector3d(0.1 * unit(rng), 0.1 * unit(rng), 0.9 + 0.2 * unit(rng));
        const Eigen::Matrix3d r =
            (near_gt ? RandomRotation(rng, 5.0 * M_PI / 180.0) : RandomRotation(rng, M_PI)) *
            gt.rotation;
        est.rotation = off == 0.0 ? Float32(r) : OffBy(rng, r, off);
        est.translation = gt.translation + 0.01 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        const double e = FrobeniusOff(est.rotation);
        // Past rounding (not the fast path) and within the certified search's limit.
        ASSERT_GT((est.rotation.transpose() * est.rotation - Eigen::Matrix3d::Identity())
                      .cwiseAbs()
                      .maxCoeff(),
                  kOrthonormalAtRounding);
        ASSERT_LE(e, kCertifiedSearchLimit);
        if (off > 0) {
          ASSERT_NEAR(e, off, 0.01 * off);
        }
        const double brute = MeanNearestDistanceCameraBruteForce(points, gt, est);
        for (const auto& index : indexes) {
          EXPECT_EQ(index->MeanNearestDistance(gt, est), brute)
              << name << " leaf " << index->leaf_size() << " off " << e << " near " << near_gt
              << " kernels " << index->simd_path();
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 40);
}

// Near-ties: at each site c (a point of the model frame), two model points q1 = c + s e0 and
// q2 = c + s (1 - kappa) e1, and a model point p that the ground truth maps onto c: with the
// estimate R_e = Q D, D = diag(1, 1 + eps, 1), and gt = (Q, t_e - Q f), p = f + D c has
// y = R_e^-1 (g - t_e) = c. In the model frame q2 is nearer (s (1 - kappa) < s), in the camera
// frame q1 is (||D (q2 - c)|| = s (1 - kappa)(1 + eps) > s for kappa < eps / (1 + eps)). A
// search that takes the model-frame nearest without widening its radius gets the wrong point;
// the certified search must not.
TEST(ModelIndex, AddsNearTiesBetweenTwoModelPointsAreExact) {
  std::mt19937_64 rng(2817);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double eps : {6e-8, 1e-7, 1e-5, 1e-3}) {
    const double s = 0.02;
    const Eigen::Vector3d f(0.0, 0.0, 0.5);
    const Eigen::Vector3d stretch(1.0, 1.0 + eps, 1.0);
    std::vector<Eigen::Vector3d> points;
    constexpr int kSites = 6;
    for (int k = 0; k < kSites; ++k) {
      const Eigen::Vector3d c(0.1 * k - 0.25, 0.1 * (k % 2), 0.0);
      const double kappa = eps * (0.2 + 0.1 * k);
      points.push_back(c + Eigen::Vector3d(s, 0.0, 0.0));
      points.push_back(c + Eigen::Vector3d(0.0, s * (1.0 - kappa), 0.0));
      points.push_back(f + stretch.asDiagonal() * c);
    }
    for (int k = 0; k < 400; ++k) {  // clutter around f, far from every site
      points.push_back(f + 0.1 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    }
    const Eigen::Matrix3d q = RandomRotation(rng, M_PI);
    Rigid3 est;
    est.rotation = q * stretch.asDiagonal();
    est.translation = Eigen::Vector3d(0.05, -0.02, 0.8);
    Rigid3 gt;
    gt.rotation = q;
    gt.translation = est.translation - q * f;
    const double brute = MeanNearestDistanceCameraBruteForce(points, gt, est);
    const double naive = ModelFrameArgminMean(points, gt, est);
    // The case is adversarial: the unwidened model-frame argmin is measurably wrong.
    const double n = static_cast<double>(points.size());
    ASSERT_GT(naive - brute, 0.1 * eps * s / n) << eps;
    for (const auto& index : Indexes(points)) {
      EXPECT_EQ(index->MeanNearestDistance(gt, est), brute)
          << "eps " << eps << " leaf " << index->leaf_size() << " kernels " << index->simd_path();
    }
  }
}

// The certified search's scan (ScanSecondFn) on every kernel set and both tag masks (0xFFFF: the
// AVX2 kernels' 16-bit blend; 0x1FFFF: their and + or, as for models above 65 536 points), with
// the state in place and gathered by `active`, with and without a threshold array: b1 names the
// nearest point in its tag and is its squared distance up to the tag, b2 the second nearest's,
// w = min(w, wa b1 + wb), and the result is the largest threshold.
TEST(ModelIndexKernels, ScanSecondKeepsTheTwoNearestTagged) {
  namespace kernels = model_index_kernels;
  std::vector<const kernels::Kernels*> sets = {&kernels::PortableKernels()};
  if (kernels::Avx2Supported()) sets.push_back(&kernels::Avx2Kernels());
  if (kernels::Avx512Supported()) sets.push_back(&kernels::Avx512Kernels());
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> coord(-0.1, 0.1);
  const double wa = 1.0 + 1e-6, wb = 1e-12;
  constexpr uint32_t kBegin = 3, kEnd = 3 + 45;
  std::vector<double> x0(kEnd + 8), x1(kEnd + 8), x2(kEnd + 8);
  std::vector<double> xx(kEnd + 8);
  std::vector<uint64_t> positions(kEnd + 8);
  for (uint32_t j = 0; j < kEnd + 8; ++j) {
    x0[j] = coord(rng);
    x1[j] = coord(rng);
    x2[j] = coord(rng);
    xx[j] = x0[j] * x0[j] + x1[j] * x1[j] + x2[j] * x2[j];
    positions[j] = j;
  }
  for (const uint64_t tag : {uint64_t{0xFFFF}, uint64_t{0x1FFFF}}) {
    // The relative change of a distance by its tag, doubled for the rounding.
    const double tag_error = std::ldexp(static_cast<double>(tag) + 1.0, -51);
    for (uint32_t count = 1; count <= 19; count += 3) {
      const uint32_t lanes = (count + 3) & ~uint32_t{3};
      std::vector<double> c0(lanes), c1(lanes), c2(lanes);
      std::vector<uint32_t> active(lanes);
      for (uint32_t i = 0; i < lanes; ++i) {
        c0[i] = coord(rng);
        c1[i] = coord(rng);
        c2[i] = coord(rng);
        active[i] = i < count ? 2 * i + 1 : 0;  // the state of query i at entry 2 i + 1
      }
      for (const kernels::Kernels* set : sets) {
        for (const bool gathered : {false, true}) {
          for (const bool thresholds : {false, true}) {
            const size_t size = 2 * lanes + 8;
            std::vector<double> b1(size, std::numeric_limits<double>::infinity()), b2 = b1;
            std::vector<double> w(size, 1e-3);  // above some thresholds, below others
            const double largest = set->scan_second(
                x0.data(), x1.data(), x2.data(), xx.data(), positions.data(), kBegin, kEnd,
                c0.data(), c1.data(), c2.data(), gathered ? active.data() : nullptr, count,
                b1.data(), b2.data(), thresholds ? w.data() : nullptr, wa, wb, tag);
            double expected_largest = 0.0;
            for (uint32_t i = 0; i < count; ++i) {
              const uint32_t a = gathered ? active[i] : i;
              std::vector<std::pair<double, uint32_t>> d;
              for (uint32_t j = kBegin; j < kEnd; ++j) {
                const double e0 = x0[j] - c0[i], e1 = x1[j] - c1[i], e2 = x2[j] - c2[i];
                d.emplace_back(e0 * e0 + e1 * e1 + e2 * e2, j);
              }
              std::sort(d.begin(), d.end());
              const std::string where = std::string(set->name) + ", tag " + std::to_string(tag) +
                                        ", " + std::to_string(count) + " queries, query " +
                                        std::to_string(i) + (gathered ? ", gathered" : "") +
                                        (thresholds ? ", with w" : "");
              ASSERT_GT(d[1].first, d[0].first * (1.0 + 1e-6)) << where << ": a near-tie";
              EXPECT_EQ(std::bit_cast<uint64_t>(b1[a]) & tag, d[0].second) << where;
              EXPECT_NEAR(b1[a], d[0].first, tag_error * d[0].first + 1e-15) << where;
              EXPECT_NEAR(b2[a], d[1].first, tag_error * d[1].first + 1e-15) << where;
              const double threshold = std::min(
                  thresholds ? 1e-3 : std::numeric_limits<double>::infinity(), wa * b1[a] + wb);
              if (thresholds) {
                EXPECT_NEAR(w[a], threshold, 1e-15 * threshold) << where;
              }
              expected_largest = std::max(expected_largest, threshold);
            }
            EXPECT_NEAR(largest, expected_largest, 1e-15 * expected_largest)
                << set->name << ", tag " << tag << ", " << count << " queries";
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace posebench
