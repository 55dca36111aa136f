#include "metrics/model_index.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "core/object_classes.h"
#include "loaders/models/point_set.h"
#include "metrics/model_index_kernels.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

Rigid3 RandomPose(std::mt19937_64& rng, double angle_max_rad, double translation_max_m) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
  axis.normalize();
  const double angle = angle_max_rad * (0.5 * (unit(rng) + 1.0));
  Rigid3 pose;
  pose.rotation = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  pose.translation = translation_max_m * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  return pose;
}

TEST(ModelIndex, NearestEqualsBruteForceOnRandomCloud) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::vector<Eigen::Vector3d> points(500);
  for (auto& p : points) p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  const auto index = ModelIndex::Create(points);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x(normal(rng), normal(rng), normal(rng));
    double best = 1e300;
    for (const auto& q : points) best = std::min(best, (x - q).squaredNorm());
    EXPECT_NEAR(index->Nearest(x).second, best, 1e-15);
  }
}

// Small and degenerate clouds (one point, duplicates, a flat grid, odd leaf sizes): the batched
// per-leaf search and Nearest() agree with brute force, bit for bit on repeated calls.
TEST(ModelIndex, EqualsBruteForceOnSmallAndDegenerateClouds) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 0.03);
  std::vector<std::vector<Eigen::Vector3d>> clouds = {{{0.01, 0.02, 0.03}}};
  std::vector<Eigen::Vector3d> duplicates;
  for (int i = 0; i < 40; ++i) duplicates.emplace_back(0.01 * (i % 3), 0.0, 0.0);
  clouds.push_back(duplicates);
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 13; ++j) flat.emplace_back(0.005 * i, 0.004 * j, 0.0);
  }
  clouds.push_back(flat);
  std::vector<Eigen::Vector3d> blob(301);
  for (auto& p : blob) p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  clouds.push_back(blob);
  for (const auto& cloud : clouds) {
    for (int leaf_size : {1, 3, 8, 64}) {
      const auto index = ModelIndex::Create(cloud, {.leaf_size = leaf_size});
      for (int trial = 0; trial < 6; ++trial) {
        const Rigid3 pose = RandomPose(rng, trial < 3 ? 0.1 : M_PI, trial < 3 ? 0.01 : 0.05);
        const double tree = index->MeanNearestDistance(pose);
        const double brute = MeanNearestDistanceBruteForce(cloud, pose);
        EXPECT_EQ(tree, brute) << cloud.size() << " leaf " << leaf_size;
        EXPECT_EQ(index->MeanNearestDistance(pose), tree);
        const Eigen::Vector3d x = pose * cloud[0];
        double best = 1e300;
        for (const auto& q : cloud) best = std::min(best, (x - q).squaredNorm());
        const auto [nearest, dist2] = index->Nearest(x);
        EXPECT_EQ(dist2, best);
        EXPECT_EQ((x - cloud[nearest]).squaredNorm(), best);
      }
    }
  }
}

TEST(ModelIndex, IdentityGivesZero) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const auto index = ModelIndex::Create(points);
  EXPECT_EQ(index->MeanNearestDistance(Rigid3::Identity()), 0.0);
}

TEST(ModelIndex, LeafSizeOptionIsChecked) {
  std::string error;
  EXPECT_TRUE(ModelIndexOptions{}.Check(&error));
  EXPECT_TRUE(ModelIndexOptions{.leaf_size = 1024}.Check(&error));
  EXPECT_FALSE(ModelIndexOptions{.leaf_size = -1}.Check(&error));
  EXPECT_NE(error.find("leaf_size = -1"), std::string::npos);
  EXPECT_FALSE(ModelIndexOptions{.leaf_size = 1025}.Check(&error));
  EXPECT_NE(error.find("leaf_size = 1025"), std::string::npos);
}

// leaf_size 0 (the default) takes leaves of 40 points up to 10 240 points (256 leaves, the flat
// pass) and of 64 above; a given size is kept.
TEST(ModelIndex, DefaultLeafSizeFollowsTheModelSize) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 0.05);
  const auto cloud = [&](size_t n) {
    std::vector<Eigen::Vector3d> points(n);
    for (auto& p : points) p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    return points;
  };
  EXPECT_EQ(ModelIndex::Create(cloud(2621))->leaf_size(), 40);
  EXPECT_EQ(ModelIndex::Create(cloud(10240))->leaf_size(), 40);
  EXPECT_EQ(ModelIndex::Create(cloud(10241))->leaf_size(), 64);
  EXPECT_EQ(ModelIndex::Create(cloud(100), {.leaf_size = 7})->leaf_size(), 7);
  // Exactly 40 points a leaf but one: a nearest-point query still equals brute force.
  const auto points = cloud(2621);
  const auto index = ModelIndex::Create(points);
  const Rigid3 pose = RandomPose(rng, 5.0 * M_PI / 180.0, 0.01);
  EXPECT_EQ(index->MeanNearestDistance(pose), MeanNearestDistanceBruteForce(points, pose));
}

// The acceptance test: KD-tree ADD-S equals brute force on the 21 real models, near
// ground truth and for random poses, for several leaf sizes. (The issue asked for relative
// 1e-12; since the index sums in the order of the points and the brute force does each pair's
// operations as the kernels do, the two are equal bit for bit.)
TEST(ModelIndex, EqualsBruteForceOnRealModels) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937_64 rng(2022);
  for (std::string_view name : kYcbvClassNames) {
    const auto points = ReadPointsXyz(*dir + "/models/" + std::string(name) + "/points.xyz");
    ASSERT_GE(points.size(), 2620u);
    // Each pose's brute force once (it is the cost of the test, 40x more under the sanitizers),
    // against the tree of every leaf size.
    for (int trial = 0; trial < 8; ++trial) {
      const bool near_gt = trial < 4;
      const Rigid3 pose =
          near_gt ? RandomPose(rng, 5.0 * M_PI / 180.0, 0.01) : RandomPose(rng, M_PI, 0.05);
      const double brute = MeanNearestDistanceBruteForce(points, pose);
      for (int leaf_size : {1, 2, 7, 8, 32, 40, 64, 200}) {
        const double tree =
            ModelIndex::Create(points, {.leaf_size = leaf_size})->MeanNearestDistance(pose);
        EXPECT_EQ(tree, brute) << name << " leaf " << leaf_size << " trial " << trial;
      }
    }
  }
}

// The vector kernels this CPU runs (AVX2, AVX-512), each with the name simd_path() reports.
std::vector<std::pair<SimdPath, std::string>> VectorPaths() {
  std::vector<std::pair<SimdPath, std::string>> paths;
  if (SimdAvx2Supported()) paths.emplace_back(SimdPath::kAvx2, "avx2");
  if (SimdAvx512Supported()) paths.emplace_back(SimdPath::kAvx512, "avx512");
  return paths;
}

// The AVX2, the AVX-512 and the portable kernels give the same bits (all do the same IEEE
// operations per pair, no fused multiply-add that rounds differently) on every real model, near
// ground truth and for random poses.
TEST(ModelIndex, VectorAndPortableKernelsAreBitIdentical) {
  if (VectorPaths().empty()) GTEST_SKIP() << "this CPU or build has no AVX2/FMA";
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937_64 rng(12);
  for (std::string_view name : kYcbvClassNames) {
    const auto points = ReadPointsXyz(*dir + "/models/" + std::string(name) + "/points.xyz");
    for (int leaf_size : {1, 7, 40, 64}) {
      const auto portable =
          ModelIndex::Create(points, {.leaf_size = leaf_size, .simd = SimdPath::kPortable});
      EXPECT_STRNE(portable->simd_path(), "avx2");
      EXPECT_STRNE(portable->simd_path(), "avx512");
      std::vector<std::unique_ptr<ModelIndex>> vectors;
      for (const auto& [path, path_name] : VectorPaths()) {
        vectors.push_back(ModelIndex::Create(points, {.leaf_size = leaf_size, .simd = path}));
        EXPECT_EQ(vectors.back()->simd_path(), path_name);
      }
      for (int trial = 0; trial < 4; ++trial) {
        const Rigid3 pose =
            trial < 2 ? RandomPose(rng, 5.0 * M_PI / 180.0, 0.01) : RandomPose(rng, M_PI, 0.05);
        const double expected = portable->MeanNearestDistance(pose);
        for (const auto& vector : vectors) {
          EXPECT_EQ(vector->MeanNearestDistance(pose), expected)
              << vector->simd_path() << " " << name << " leaf " << leaf_size << " trial " << trial;
        }
        // Brute force for one leaf size (EqualsBruteForceOnRealModels covers every size).
        if (leaf_size == 7) {
          EXPECT_EQ(expected, MeanNearestDistanceBruteForce(points, pose)) << name;
        }
      }
    }
  }
}

// With the vector kernels a tree of at most 256 leaves takes the flat pass over every leaf box,
// a larger one the walk; the portable kernels always walk. 3072 points make 256 leaves of 12
// points, 3073 make 257: both sides of the threshold give the same bits as the walk and as brute
// force. Needs no data. Leaf sizes 1 to 9 around them cover every tail of the
// eight-lane kernels (a leaf's queries, rounded up to 4, and the leaf count).
TEST(ModelIndex, FlatPassAndWalkAreBitIdenticalAroundTheThreshold) {
  if (VectorPaths().empty()) GTEST_SKIP() << "this CPU or build has no AVX2/FMA";
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal(0.0, 0.04);
  std::vector<Eigen::Vector3d> points(3073);
  for (auto& p : points) p = Eigen::Vector3d(normal(rng), normal(rng), 2.0 * normal(rng));
  // Every vector path against the walk of the portable kernels and brute force, bit for bit.
  const auto compare = [&](const std::vector<Eigen::Vector3d>& cloud, int leaf_size) {
    const auto walk =
        ModelIndex::Create(cloud, {.leaf_size = leaf_size, .simd = SimdPath::kPortable});
    for (const auto& [path, path_name] : VectorPaths()) {
      const auto vector = ModelIndex::Create(cloud, {.leaf_size = leaf_size, .simd = path});
      for (int trial = 0; trial < 4; ++trial) {
        const Rigid3 pose =
            trial < 2 ? RandomPose(rng, 5.0 * M_PI / 180.0, 0.01) : RandomPose(rng, M_PI, 0.05);
        const double a = vector->MeanNearestDistance(pose);
        EXPECT_EQ(a, walk->MeanNearestDistance(pose))
            << path_name << " " << cloud.size() << " points, leaf " << leaf_size << " trial "
            << trial;
        EXPECT_EQ(a, MeanNearestDistanceBruteForce(cloud, pose))
            << path_name << " " << cloud.size() << " points, leaf " << leaf_size << " trial "
            << trial;
      }
    }
  };
  compare(std::vector<Eigen::Vector3d>(points.begin(), points.begin() + 3072), 12);
  compare(points, 12);
  // Small clouds: every leaf size from 1 to 9 on 37 points (a flat pass of 5 to 37 leaves).
  const std::vector<Eigen::Vector3d> small(points.begin(), points.begin() + 37);
  for (int leaf_size = 1; leaf_size <= 9; ++leaf_size) compare(small, leaf_size);
}

// POSEBENCH_SIMD=sse2 forces the portable kernels and POSEBENCH_SIMD=avx2 caps them at AVX2
// (ctest runs the ModelIndex tests once more with each: metrics_test_simd_sse2,
// metrics_test_simd_avx2); otherwise kAuto takes the widest the CPU has.
TEST(ModelIndex, SimdPathFollowsTheEnvironment) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}};
  const char* env_value = std::getenv("POSEBENCH_SIMD");
  const std::string env = env_value == nullptr ? "" : env_value;
  const std::string chosen = ModelIndex::Create(points)->simd_path();
  const std::string portable =
      ModelIndex::Create(points, {.simd = SimdPath::kPortable})->simd_path();
  EXPECT_TRUE(portable == "sse2" || portable == "scalar") << portable;
  if (env == "sse2") {
    EXPECT_EQ(chosen, portable);
  } else if (env == "avx2" || !SimdAvx512Supported()) {
    EXPECT_EQ(chosen, SimdAvx2Supported() ? "avx2" : portable);
  } else {
    EXPECT_EQ(chosen, "avx512");
  }
  std::string error;
  EXPECT_EQ(ModelIndexOptions{.simd = SimdPath::kAvx2}.Check(&error), SimdAvx2Supported());
  EXPECT_EQ(ModelIndexOptions{.simd = SimdPath::kAvx512}.Check(&error), SimdAvx512Supported());
  if (!SimdAvx512Supported()) {
    EXPECT_NE(error.find("ModelIndexOptions.simd = avx512"), std::string::npos) << error;
  }
}

// Every kernel set's sort of the flat pass's candidate keys equals std::sort, for every count up
// to 72 (the vector rank path's limit is 64, insertion beyond and in the portable set) and up to
// 300 (a flat pass has at most 256 leaves), with the extreme keys.
TEST(ModelIndexKernels, SortKeysEqualsStdSort) {
  namespace kernels = model_index_kernels;
  std::vector<const kernels::Kernels*> sets = {&kernels::PortableKernels()};
  if (kernels::Avx2Supported()) sets.push_back(&kernels::Avx2Kernels());
  if (kernels::Avx512Supported()) sets.push_back(&kernels::Avx512Kernels());
  std::mt19937_64 rng(7);
  std::vector<uint32_t> counts;
  for (uint32_t n = 0; n <= 72; ++n) counts.push_back(n);
  for (uint32_t n : {200u, 255u, 256u, 257u, 300u}) counts.push_back(n);
  for (const uint32_t n : counts) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<uint64_t> keys;
      if (n > 0) keys.push_back(trial % 2 == 0 ? 0 : (uint64_t{1} << 63) - 1);
      while (keys.size() < n) {
        const uint64_t key = rng() >> 1;  // below 2^63
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
      }
      std::shuffle(keys.begin(), keys.end(), rng);
      std::vector<uint64_t> expected = keys;
      std::sort(expected.begin(), expected.end());
      for (const kernels::Kernels* set : sets) {
        std::vector<uint64_t> out(n + 1, 12345);
        set->sort_keys(keys.data(), n, out.data());
        EXPECT_EQ(out.back(), 12345u) << set->name << ", n = " << n << ": wrote past n";
        out.pop_back();
        EXPECT_EQ(out, expected) << set->name << ", n = " << n;
      }
    }
  }
}

// Every kernel set's leaf scan equals the portable one for every count of queries up to 20 and
// every leaf length up to 50 (the vector scans take the last few queries one at a time, eight or
// four points a lane, when that is fewer steps): the same bests bit for bit and the same largest
// one. The points just past the leaf coincide with the queries, so a scan that read them into its
// minimum would give 0.
TEST(ModelIndexKernels, ScanLeafEqualsPortableForEveryCountAndLength) {
  namespace kernels = model_index_kernels;
  std::vector<const kernels::Kernels*> sets;
  if (kernels::Avx2Supported()) sets.push_back(&kernels::Avx2Kernels());
  if (kernels::Avx512Supported()) sets.push_back(&kernels::Avx512Kernels());
  if (sets.empty()) GTEST_SKIP() << "this CPU or build has no AVX2/FMA";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-0.1, 0.1);
  for (uint32_t count = 1; count <= 20; ++count) {
    const uint32_t lanes = (count + 3) & ~uint32_t{3};
    std::vector<double> c0(lanes), c1(lanes), c2(lanes), best(lanes);
    for (uint32_t i = 0; i < lanes; ++i) {
      const uint32_t k = i < count ? i : 0;  // padding lanes: copies of query 0
      if (i < count) {
        c0[i] = coord(rng);
        c1[i] = coord(rng);
        c2[i] = coord(rng);
        best[i] = i % 5 == 0 ? 1e-6 : 1.0;  // some bests below every distance
      } else {
        c0[i] = c0[k];
        c1[i] = c1[k];
        c2[i] = c2[k];
        best[i] = best[k];
      }
    }
    for (uint32_t begin : {0u, 1u, 3u}) {
      for (uint32_t length = 1; length <= 50; ++length) {
        const uint32_t end = begin + length;
        const uint32_t size = ((end + 3) & ~uint32_t{3}) + 8;
        std::vector<double> x0(size), x1(size), x2(size);
        for (uint32_t j = 0; j < size; ++j) {
          const bool inside = j >= begin && j < end;
          x0[j] = inside ? coord(rng) : c0[j % count];
          x1[j] = inside ? coord(rng) : c1[j % count];
          x2[j] = inside ? coord(rng) : c2[j % count];
        }
        std::vector<double> expected = best;
        const double expected_largest = kernels::PortableKernels().scan_leaf(
            x0.data(), x1.data(), x2.data(), begin, end, c0.data(), c1.data(), c2.data(), count,
            expected.data());
        for (const kernels::Kernels* set : sets) {
          std::vector<double> got = best;
          const double largest = set->scan_leaf(x0.data(), x1.data(), x2.data(), begin, end,
                                                c0.data(), c1.data(), c2.data(), count, got.data());
          EXPECT_EQ(largest, expected_largest)
              << set->name << ", " << count << " queries, points [" << begin << ", " << end << ")";
          for (uint32_t i = 0; i < count; ++i) {
            EXPECT_EQ(got[i], expected[i]) << set->name << ", " << count << " queries, points ["
                                           << begin << ", " << end << "), query " << i;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace posebench
