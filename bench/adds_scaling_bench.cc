// ADD-S per pose as the model grows (1k, 10k, 100k, 1M points), with FLANN as a further
// reference (docs/performance.md, "Model size" and "FLANN"):
//   a_static_index:  posebench's ModelIndex (built once per model, not timed);
//   b_rebuilt_tree:  nanoflann tree built on the estimated points for every pose (the
//                    YCB-Video toolbox / bop_toolkit way, as in adds_bench);
//   flann_exact:     FLANN's exact single kd-tree (KDTreeSingleIndexParams, leaf 10), rebuilt
//                    per pose;
//   flann_approx:    FLANN's default approximate search (KDTreeIndexParams: 4 randomized trees,
//                    SearchParams: 32 checks), rebuilt per pose.
// Models: three YCB-Video objects; 1k = a fixed random subset of points.xyz, 10k..1M = points
// drawn uniformly on textured.obj's surface (fixed seed), the density of BOP's meshes or
// VideoPose's 100k-point clouds. Before timing, every method is compared with brute force (up to
// 10k points) or with the nanoflann tree (exact; above), and FLANN's approximate search is
// scored: the share of points whose nearest neighbour it gets wrong and its ADD-S error.
// --max_points=N / --min_points=N run only the sizes up to / from N. FLANN runs up to 100k points
// (kFlannMaxPoints); at 1M points the static index is checked against the nanoflann tree and timed
// with it.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <flann/flann.hpp>

#include "bench/bench_common.h"
#include "core/rigid3.h"
#include "loaders/models/mesh.h"
#include "loaders/models/point_set.h"
#include "metrics/model_index.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

const char* const kObjects[] = {"002_master_chef_can", "006_mustard_bottle", "035_power_drill"};
constexpr size_t kAllSizes[] = {1000, 10000, 100000, 1000000};
// The sizes run: those in [--min_points, --max_points] (default all).
std::vector<size_t>& Sizes() {
  static std::vector<size_t> sizes;
  return sizes;
}

struct Cloud {
  std::vector<Eigen::Vector3d> points;
  std::unique_ptr<ModelIndex> index;
};

struct Case {
  size_t cloud = 0;
  Rigid3 gt;
  Rigid3 est;
};

std::map<size_t, std::vector<Cloud>>& Clouds() {
  static std::map<size_t, std::vector<Cloud>> clouds;
  return clouds;
}

// Poses per cloud: fewer for the large sizes, so that one iteration stays near a second.
int PosesPerCloud(size_t size) { return size <= 10000 ? 8 : size <= 100000 ? 2 : 1; }

// As adds_bench: near_gt = 5 degrees and 1 cm off; random = a uniform rotation, 1 cm off.
std::vector<Case> MakeCases(size_t size, bool near_gt) {
  std::mt19937_64 rng(near_gt ? 7100 + size : 7200 + size);
  std::vector<Case> cases;
  for (size_t c = 0; c < Clouds()[size].size(); ++c) {
    for (int k = 0; k < PosesPerCloud(size); ++k) {
      Case x;
      x.cloud = c;
      x.gt.rotation = bench::UniformRotation(rng);
      x.gt.translation = Eigen::Vector3d(0.05, -0.02, 0.8);
      x.est = bench::DrawEstimate(rng, x.gt, near_gt);
      cases.push_back(x);
    }
  }
  return cases;
}

std::vector<Eigen::Vector3d> SampleSurface(const TriangleMesh& mesh, size_t n, uint64_t seed) {
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(f[0])];
    total += 0.5 * (mesh.vertices[static_cast<size_t>(f[1])] - a)
                       .cross(mesh.vertices[static_cast<size_t>(f[2])] - a)
                       .norm();
    cumulative.push_back(total);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t t = static_cast<size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) -
        cumulative.begin());
    const Eigen::Vector3i& f = mesh.faces[std::min(t, mesh.faces.size() - 1)];
    const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
    points.push_back((1 - r1) * mesh.vertices[static_cast<size_t>(f[0])] +
                     r1 * (1 - r2) * mesh.vertices[static_cast<size_t>(f[1])] +
                     r1 * r2 * mesh.vertices[static_cast<size_t>(f[2])]);
  }
  return points;
}

double StaticIndex(const Cloud& cloud, const Case& c) {
  return cloud.index->MeanNearestDistance(c.est.Inverse() * c.gt);
}

double RebuiltTree(const Cloud& cloud, const Case& c) {
  return bench::AddsRebuiltTree(cloud.points, c.gt, c.est);
}

// FLANN rebuilt per pose; the squared distances of every ground-truth point to its neighbour.
std::vector<double> FlannDist2(const Cloud& cloud, const Case& c, bool exact) {
  const size_t n = cloud.points.size();
  std::vector<double> est(3 * n), gt(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d e = c.est * cloud.points[i];
    const Eigen::Vector3d g = c.gt * cloud.points[i];
    for (int d = 0; d < 3; ++d) {
      est[3 * i + static_cast<size_t>(d)] = e[d];
      gt[3 * i + static_cast<size_t>(d)] = g[d];
    }
  }
  const flann::Matrix<double> data(est.data(), n, 3);
  flann::seed_random(1);
  flann::Index<flann::L2<double>> index(
      data, exact ? flann::IndexParams(flann::KDTreeSingleIndexParams(10))
                  : flann::IndexParams(flann::KDTreeIndexParams(4)));
  index.buildIndex();
  std::vector<size_t> indices(n);
  std::vector<double> dist2(n);
  flann::Matrix<size_t> indices_m(indices.data(), n, 1);
  flann::Matrix<double> dist2_m(dist2.data(), n, 1);
  const flann::Matrix<double> queries(gt.data(), n, 3);
  index.knnSearch(queries, indices_m, dist2_m, 1, flann::SearchParams(32));
  return dist2;
}

double FlannAdds(const Cloud& cloud, const Case& c, bool exact) {
  double sum = 0.0;
  for (double d2 : FlannDist2(cloud, c, exact)) sum += std::sqrt(d2);
  return sum / static_cast<double>(cloud.points.size());
}

enum class Method { kStatic, kRebuilt, kFlannExact, kFlannApprox };
const char* MethodName(Method m) {
  switch (m) {
    case Method::kStatic:
      return "a_static_index";
    case Method::kRebuilt:
      return "b_rebuilt_tree";
    case Method::kFlannExact:
      return "flann_exact";
    case Method::kFlannApprox:
      return "flann_approx";
  }
  return "?";
}

double Run(Method m, const Cloud& cloud, const Case& c) {
  switch (m) {
    case Method::kStatic:
      return StaticIndex(cloud, c);
    case Method::kRebuilt:
      return RebuiltTree(cloud, c);
    case Method::kFlannExact:
      return FlannAdds(cloud, c, true);
    case Method::kFlannApprox:
      return FlannAdds(cloud, c, false);
  }
  return 0.0;
}

const std::vector<Case>& Cases(size_t size, bool near_gt) {
  static std::map<std::pair<size_t, bool>, std::vector<Case>> cases;
  auto& v = cases[{size, near_gt}];
  if (v.empty()) v = MakeCases(size, near_gt);
  return v;
}

void BM_Adds(benchmark::State& state, Method m, size_t size, bool near_gt) {
  const std::vector<Case>& cases = Cases(size, near_gt);
  const std::vector<Cloud>& clouds = Clouds()[size];
  for (auto _ : state) {
    double sum = 0.0;
    for (const Case& c : cases) sum += Run(m, clouds[c.cloud], c);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cases.size()));
  if (m == Method::kStatic) state.SetLabel(clouds[0].index->simd_path());  // the kernels that ran
}

// FLANN runs up to this many points: beyond, its searches take minutes a pose on this machine.
constexpr size_t kFlannMaxPoints = 100000;

// Exactness of every exact method, and the approximate search's error, on the benchmarked poses.
bool Verify() {
  bool ok = true;
  for (size_t size : Sizes()) {
    for (bool near_gt : {true, false}) {
      double worst = 0.0, approx_worst = 0.0;
      size_t wrong = 0, total = 0;
      for (const Case& c : Cases(size, near_gt)) {
        const Cloud& cloud = Clouds()[size][c.cloud];
        const double reference =
            size <= 10000 ? MeanNearestDistanceBruteForce(cloud.points, c.est.Inverse() * c.gt)
                          : RebuiltTree(cloud, c);
        worst = std::max(worst, std::abs(StaticIndex(cloud, c) - reference) / reference);
        if (size > kFlannMaxPoints) continue;
        for (Method m : {Method::kRebuilt, Method::kFlannExact}) {
          worst = std::max(worst, std::abs(Run(m, cloud, c) - reference) / reference);
        }
        const std::vector<double> exact = FlannDist2(cloud, c, true);
        const std::vector<double> approx = FlannDist2(cloud, c, false);
        for (size_t i = 0; i < exact.size(); ++i) wrong += approx[i] > exact[i] ? 1 : 0;
        total += exact.size();
        approx_worst =
            std::max(approx_worst, std::abs(FlannAdds(cloud, c, false) - reference) / reference);
      }
      if (size > kFlannMaxPoints) {
        fmt::print(
            "{:>8} points, {:<7}: static index vs nanoflann: max relative difference "
            "{:.3g}; FLANN not run above {} points\n",
            size, near_gt ? "near_gt" : "random", worst, kFlannMaxPoints);
      } else {
        fmt::print(
            "{:>8} points, {:<7}: exact methods vs {}: max relative difference {:.3g}; "
            "flann_approx: wrong nearest neighbour for {:.3f}% of points, ADD-S off by up to "
            "{:.3g} relative\n",
            size, near_gt ? "near_gt" : "random", size <= 10000 ? "brute force" : "nanoflann",
            worst, 100.0 * static_cast<double>(wrong) / static_cast<double>(total), approx_worst);
      }
      ok = ok && worst <= 1e-12;
    }
  }
  return ok;
}

bool Load(const std::string& ycbv) {
  for (const char* object : kObjects) {
    const std::string dir = ycbv + "/models/" + object;
    const std::vector<Eigen::Vector3d> points = ReadPointsXyz(dir + "/points.xyz");
    const TriangleMesh mesh = LoadMesh(dir + "/textured.obj");
    for (size_t size : Sizes()) {
      Cloud cloud;
      if (size < points.size()) {
        std::vector<size_t> order(points.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::mt19937_64 rng(size);
        std::shuffle(order.begin(), order.end(), rng);
        for (size_t i = 0; i < size; ++i) cloud.points.push_back(points[order[i]]);
      } else {
        cloud.points = SampleSurface(mesh, size, 99 + size);
      }
      cloud.index = ModelIndex::Create(cloud.points);
      Clouds()[size].push_back(std::move(cloud));
    }
  }
  return true;
}

}  // namespace
}  // namespace posebench

int main(int argc, char** argv) {
  using namespace posebench;
  size_t max_points = 1000000;
  size_t min_points = 0;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--max_points=", 0) == 0) {
      max_points = std::stoul(arg.substr(13));
    } else if (arg.rfind("--min_points=", 0) == 0) {
      min_points = std::stoul(arg.substr(13));
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  for (size_t size : kAllSizes) {
    if (size >= min_points && size <= max_points) Sizes().push_back(size);
  }
  if (Sizes().empty()) {
    fmt::print("adds_scaling_bench: no model size in [--min_points, --max_points]\n");
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  const auto ycbv = testing_support::RealYcbvDir();
  if (!ycbv) {
    fmt::print(
        "adds_scaling_bench: real data absent ({}/ycbv); set POSEBENCH_DATA. Nothing to "
        "benchmark.\n",
        testing_support::SharedDataDir());
    return 0;
  }
  Load(*ycbv);
  fmt::print(
      "ModelIndex kernels: {} (POSEBENCH_SIMD=sse2 forces the portable ones, POSEBENCH_SIMD=avx2 "
      "caps them at AVX2)\n",
      Clouds().begin()->second[0].index->simd_path());
  bench::PrintLoadAverage("at the start");
  if (!Verify()) {
    fmt::print("adds_scaling_bench: an exact method disagrees; not benchmarking\n");
    return 3;
  }
  for (size_t size : Sizes()) {
    for (bool near_gt : {true, false}) {
      for (Method m :
           {Method::kStatic, Method::kRebuilt, Method::kFlannExact, Method::kFlannApprox}) {
        const bool flann = m == Method::kFlannExact || m == Method::kFlannApprox;
        if (flann && size > kFlannMaxPoints) continue;
        auto* b = benchmark::RegisterBenchmark(
            fmt::format("ADDS/{}/{}/{}", size, near_gt ? "near_gt" : "random", MethodName(m))
                .c_str(),
            BM_Adds, m, size, near_gt);
        b->Unit(benchmark::kMillisecond);
        if (size >= 100000) b->Iterations(1);
      }
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  bench::PrintLoadAverage("at the end");
  benchmark::Shutdown();
  return 0;
}
