// Evaluating the 2949 YCB-Video keyframes for one method, loading and metrics, as
// `posebench evaluate` does (eval/evaluate.h). The keyframes' ground truth (data/SSSS/FFFFFF-
// meta.mat) is not in $POSEBENCH_DATA, so the benchmark writes a stand-in once: for each
// keyframe, ground truth = PoseCNN's `poses_icp` of that keyframe (the real result files), in the
// real meta.mat layout, with a compressed 480x640x3 float `vertmap` like every real file (which
// evaluation must never read). The method evaluated is PoseCNN's `poses` from the real files,
// against the real models. Reported: seconds per full evaluation at 1 and 2 threads, and as a
// reference in the same binary, the loading alone (ground truth + results, no metrics).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <stdlib.h>

#include <fmt/format.h>

#include "core/object_classes.h"
#include "core/parallel.h"
#include "eval/evaluate.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_writer.h"
#include "loaders/open_dataset.h"
#include "metrics/model_index.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;

struct Setup {
  std::string ycbv;     // $POSEBENCH_DATA/ycbv
  std::string dataset;  // the stand-in dataset root
  std::unique_ptr<Dataset> opened;
  std::vector<FrameId> frames;
};

// Writes ROOT/{image_sets,models,data} once (reused when ROOT/.complete-v2 exists; v2 = the real
// files' variable order).
void WriteStandIn(const std::string& ycbv, const std::string& root) {
  if (fs::exists(root + "/.complete-v2")) return;
  std::cerr << "writing the stand-in dataset (once) to " << root << "\n";
  fs::create_directories(root + "/image_sets");
  fs::copy_file(ycbv + "/image_sets/keyframe.txt", root + "/image_sets/keyframe.txt",
                fs::copy_options::overwrite_existing);
  fs::copy_file(ycbv + "/image_sets/classes.txt", root + "/image_sets/classes.txt",
                fs::copy_options::overwrite_existing);
  std::error_code ec;
  fs::create_directory_symlink(fs::absolute(ycbv + "/models"), root + "/models", ec);
  const std::vector<FrameId> keyframes = ReadFrameList(root + "/image_sets/keyframe.txt");
  const auto icp = OpenPoseCnnDump(ycbv + "/results_PoseCNN_RSS2018", "poses_icp", keyframes);
  std::vector<float> vertmap(480 * 640 * 3);
  for (size_t i = 0; i < vertmap.size(); ++i) vertmap[i] = static_cast<float>(i % 640) * 1e-4f;
  for (const FrameId& id : keyframes) {
    const FrameEstimates est = icp->Read(id);
    const std::string path =
        fmt::format("{}/data/{:04d}/{:06d}-meta.mat", root, id.scene, id.frame);
    fs::create_directories(fs::path(path).parent_path());
    std::vector<double> poses;
    std::vector<uint8_t> classes;
    for (const Estimate& e : est.estimates) {
      bool seen = false;
      for (uint8_t c : classes) seen = seen || c == e.class_index;
      if (seen || !e.pose.ok()) continue;
      classes.push_back(static_cast<uint8_t>(e.class_index));
      poses.resize(classes.size() * 12);
      const size_t n = classes.size() - 1;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 4; ++j) {
          poses[static_cast<size_t>(i + 3 * j) + 12 * n] =
              j < 3 ? e.pose.pose.rotation(i, j) : e.pose.pose.translation(i);
        }
      }
    }
    // The variables in the order of the real files (meta_samples/): vertmap before poses, so a
    // reader must get past its header to reach poses.
    MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
    out.WriteUint8("cls_indexes", classes, {classes.size(), 1});
    out.WriteUint16("factor_depth", std::vector<uint16_t>{10000}, {1, 1});
    const Eigen::Matrix3d k = kYcbvCamera1.Matrix();
    out.WriteDouble("intrinsic_matrix", std::vector<double>(k.data(), k.data() + 9), {3, 3});
    const std::vector<double> rt = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    out.WriteDouble("rotation_translation_matrix", rt, {3, 4});
    out.WriteSingle("vertmap", vertmap, {480, 640, 3});
    out.WriteDouble("poses", poses, {3, 4, classes.size()});
    out.WriteDouble("center", std::vector<double>(2 * classes.size(), 320.0), {classes.size(), 2});
    out.Close();
  }
  std::ofstream(root + "/.complete-v2") << "ok\n";
}

Setup* GetSetup() {
  static Setup* setup = [] {
    auto* s = new Setup;
    const auto ycbv = testing_support::RealYcbvDir();
    if (!ycbv) return s;
    s->ycbv = *ycbv;
    s->dataset = (fs::temp_directory_path() / "posebench-bench-ycbv-keyframes").string();
    WriteStandIn(s->ycbv, s->dataset);
    s->opened = OpenYcbvDataset(s->dataset);
    s->frames = s->opened->DefaultFrames();
    return s;
  }();
  return setup;
}

void BM_Evaluate2949Keyframes(benchmark::State& state) {
  Setup* s = GetSetup();
  if (!s->opened) {
    state.SkipWithError("real data absent: set POSEBENCH_DATA");
    return;
  }
  EvaluateOptions options;
  options.threads = static_cast<int>(state.range(0));
  double all_add = 0.0;
  for (auto _ : state) {
    std::vector<MethodInput> methods(1);
    methods[0].name = "PoseCNN";
    methods[0].dump =
        OpenPoseCnnDump(s->ycbv + "/results_PoseCNN_RSS2018", "poses", s->opened->KeyframeList());
    const ResultsFile r = Evaluate(*s->opened, s->frames, methods, options);
    all_add = r.methods[0].summary.rows.at("ALL").add_auc;
    benchmark::DoNotOptimize(all_add);
  }
  state.counters["frames"] = static_cast<double>(s->frames.size());
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(s->frames.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Evaluate2949Keyframes)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);

// Reference: loading alone (every keyframe's ground truth and PoseCNN results, no metrics), on
// 1 and 2 threads as Evaluate() loads (ParallelFor over frames, dynamic schedule; one open per
// file: LoadFrameGtIfPresent, ReadIfPresent).
void BM_LoadOnly2949Keyframes(benchmark::State& state) {
  Setup* s = GetSetup();
  if (!s->opened) {
    state.SkipWithError("real data absent: set POSEBENCH_DATA");
    return;
  }
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const auto dump =
        OpenPoseCnnDump(s->ycbv + "/results_PoseCNN_RSS2018", "poses", s->opened->KeyframeList());
    std::vector<size_t> n(s->frames.size());
    ParallelFor(static_cast<int64_t>(s->frames.size()), threads, [&](int64_t i) {
      const FrameId& id = s->frames[static_cast<size_t>(i)];
      n[static_cast<size_t>(i)] = s->opened->LoadFrameGtIfPresent(id)->instances.size() +
                                  dump->ReadIfPresent(id)->estimates.size();
    });
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_LoadOnly2949Keyframes)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);

}  // namespace
}  // namespace posebench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  const std::vector<Eigen::Vector3d> one = {{0, 0, 0}};
  std::cout
      << "ModelIndex kernels: " << posebench::ModelIndex::Create(one)->simd_path()
      << " (POSEBENCH_SIMD=sse2 forces the portable ones, POSEBENCH_SIMD=avx2 caps them at AVX2)\n";
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) {
    std::cout << "load average at the start: " << load[0] << " " << load[1] << " " << load[2]
              << "\n";
  }
  benchmark::RunSpecifiedBenchmarks();
  if (getloadavg(load, 3) == 3) {
    std::cout << "load average at the end: " << load[0] << " " << load[1] << " " << load[2] << "\n";
  }
  benchmark::Shutdown();
  return 0;
}
