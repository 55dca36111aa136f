// The network heads at the paper's sizes with random weights (synth/heads/synthetic_weights.h), run
// as the predictors run them: one frame at a time, 5 objects a frame, each frame's encoder output
// reused by later windows (transformer). Reported per benchmark: frames/s, object-windows/s and
// GFLOP/s (multiply-adds x 2 of what the head computes, nets TemporalHead::MacsPerWindow), on
// each SIMD path this CPU has and on 1 and 2 threads; the matrix product alone at the head's
// shapes; the measured FMA peak of one core; and, before any benchmark (in child processes),
// the peak resident memory of loading and of running each head. docs/performance.md
// ("Network heads") has the numbers; scripts/bench-nets reruns them.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <time.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>

#include <fmt/format.h>

#include "nets/kernels.h"
#include "nets/temporal_head.h"
#include "synth/heads/synthetic_weights.h"

namespace posebench::nets {
namespace {

constexpr int64_t kObjects = 5;

// CPU seconds of the whole process (every thread): with the machine shared, GFLOP per CPU-second
// shows the kernels' efficiency when wall-clock rates are diluted by other load.
double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
constexpr int64_t kFrames = 48;

// A dump of kFrames frames, kObjects objects in each, random features of `shape`.
FeatureDump RandomDump(const std::vector<int64_t>& shape) {
  FeatureDump d;
  d.path = "random";
  d.slots = kObjects;
  d.feature_shape = shape;
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  for (int64_t f = 0; f < kFrames; ++f) {
    d.frame_ids.push_back(f + 1);
    for (int64_t s = 0; s < kObjects; ++s) {
      d.class_ids.push_back(s + 1);
      const float x = 100.0f + 40.0f * static_cast<float>(s);
      d.boxes.insert(d.boxes.end(), {x, 100, x + 60, 170});
    }
  }
  d.features.resize(static_cast<size_t>(kFrames * kObjects * d.FeatureSize()));
  for (float& v : d.features) v = normal(rng);
  return d;
}

std::unique_ptr<TemporalHead> Transformer(int64_t d, int threads) {
  synth::TransformerSizes sizes;
  sizes.d_in = d;
  sizes.d_model = d;
  const SafetensorsFile file =
      SafetensorsFile::Parse(synth::RandomTransformerWeights(sizes, 1).Serialize(), "random");
  return LoadHead(file, {0, threads}, nullptr);
}

// C_in 512 and 12 x 12 ROIs as the official PoseCNN-backbone path (model.py roi_align output_size
// (12, 12)); hidden 64, 64 and 3 x 3 kernels are assumptions (the repository never builds it).
synth::ConvGruSizes ConvSizes() { return synth::ConvGruSizes{}; }

std::unique_ptr<TemporalHead> ConvGruHead(int threads) {
  const SafetensorsFile file =
      SafetensorsFile::Parse(synth::RandomConvGruWeights(ConvSizes(), 1).Serialize(), "random");
  return LoadHead(file, {0, threads}, nullptr);
}

// One frame per iteration, in time order (the head's cache works as in `predict`).
void RunFrames(benchmark::State& state, TemporalHead& head, const FeatureDump& dump,
               int64_t length) {
  WindowRules rules;
  rules.length = length;
  const PinholeIntrinsics k{1066.778, 1067.487, 312.9869, 241.3109};
  int64_t key = 0;
  int64_t windows = 0;
  head.BeginSequence();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    const KeyframeResult r =
        EstimateKeyframe(head, dump, key, rules, TranslationMode::kLearnRefine, k);
    windows += static_cast<int64_t>(r.estimates.size());
    benchmark::DoNotOptimize(r.estimates.data());
    if (++key == dump.frames()) {
      key = 0;
      head.BeginSequence();
    }
  }
  const double macs =
      static_cast<double>(head.MacsPerWindow(length)) * static_cast<double>(windows);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["obj_windows/s"] =
      benchmark::Counter(static_cast<double>(windows), benchmark::Counter::kIsRate);
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * macs * 1e-9, benchmark::Counter::kIsRate);
  state.counters["GFLOP/cpu_s"] = 2.0 * macs * 1e-9 / (ProcessCpuSeconds() - cpu0);
  state.SetLabel(SimdPathName(ActiveSimdPath()));
}

// Args: path (0 sse2, 1 avx2+fma), threads, D, L.
void BM_Transformer(benchmark::State& state) {
  if (!SetSimdPath(state.range(0) ? SimdPath::kAvx2Fma : SimdPath::kPortable)) {
    state.SkipWithError("AVX2+FMA not supported by this CPU");
    return;
  }
  const auto threads = static_cast<int>(state.range(1));
  static std::map<std::pair<int64_t, int>, std::unique_ptr<TemporalHead>> heads;
  auto& head = heads[{state.range(2), threads}];
  if (!head) head = Transformer(state.range(2), threads);
  static std::map<int64_t, FeatureDump> dumps;
  if (!dumps.count(state.range(2))) dumps[state.range(2)] = RandomDump({state.range(2)});
  RunFrames(state, *head, dumps[state.range(2)], state.range(3));
}

// Args: path, threads, L.
void BM_ConvGru(benchmark::State& state) {
  if (!SetSimdPath(state.range(0) ? SimdPath::kAvx2Fma : SimdPath::kPortable)) {
    state.SkipWithError("AVX2+FMA not supported by this CPU");
    return;
  }
  const auto threads = static_cast<int>(state.range(1));
  static std::map<int, std::unique_ptr<TemporalHead>> heads;
  auto& head = heads[threads];
  if (!head) head = ConvGruHead(threads);
  const synth::ConvGruSizes s = ConvSizes();
  static const FeatureDump dump = RandomDump({s.c_in, s.roi, s.roi});
  RunFrames(state, *head, dump, state.range(2));
}

// The matrix product alone: M = 5 objects x L rows, K = D, N = n_mult x D (c_attn: 3, c_fc: 4).
// Args: path, threads, D, L, n_mult.
void BM_Gemm(benchmark::State& state) {
  if (!SetSimdPath(state.range(0) ? SimdPath::kAvx2Fma : SimdPath::kPortable)) {
    state.SkipWithError("AVX2+FMA not supported by this CPU");
    return;
  }
  const int64_t m = kObjects * state.range(3), k = state.range(2), n = state.range(4) * k;
  std::mt19937 rng(5);
  std::normal_distribution<float> normal;
  std::vector<float> a(static_cast<size_t>(m * k)), b(static_cast<size_t>(k * n));
  for (float& v : a) v = normal(rng);
  for (float& v : b) v = normal(rng);
  const PackedMatrix packed = PackKN(b.data(), k, n, nullptr);
  std::vector<float> c(static_cast<size_t>(m * n));
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    Gemm(a.data(), m, k, packed, c.data(), n, static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(
      2.0 * static_cast<double>(m * n * k) * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate);
  state.counters["GFLOP/cpu_s"] = 2.0 * static_cast<double>(m * n * k) *
                                  static_cast<double>(state.iterations()) * 1e-9 /
                                  (ProcessCpuSeconds() - cpu0);
  state.SetLabel(fmt::format("{} M={} N={} K={}", SimdPathName(ActiveSimdPath()), m, n, k));
}

void Register() {
  for (int path : {1, 0}) {
    for (int threads : {1, 2}) {
      for (int64_t d : {768, 1536}) {
        for (int64_t len : {2, 5, 7, 10}) {
          benchmark::RegisterBenchmark("transformer", BM_Transformer)
              ->Args({path, threads, d, len})
              ->ArgNames({"avx2", "threads", "D", "L"})
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime()
              ->MinTime(0.3);
        }
      }
      for (int64_t len : {2, 5, 7, 10}) {
        benchmark::RegisterBenchmark("convgru", BM_ConvGru)
            ->Args({path, threads, len})
            ->ArgNames({"avx2", "threads", "L"})
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(0.3);
      }
      // D = 256, N = D: B (256 KB) stays in cache, the kernel's own ceiling.
      for (auto [d, mult] :
           {std::pair<int64_t, int64_t>{256, 1}, {768, 3}, {768, 4}, {1536, 3}, {1536, 4}}) {
        {
          benchmark::RegisterBenchmark("gemm", BM_Gemm)
              ->Args({path, threads, d, 5, mult})
              ->ArgNames({"avx2", "threads", "D", "L", "N/D"})
              ->Unit(benchmark::kMicrosecond)
              ->UseRealTime()
              ->MinTime(0.3);
        }
      }
    }
  }
}

int64_t ReadStatusKb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field, 0) == 0) return std::stoll(line.substr(std::string(field).size()));
  }
  return -1;
}

// In a child process (no OpenMP thread pool in the parent yet): peak RSS of loading the head,
// then, after resetting the peak (clear_refs 5), of running 48 frames at L = 5.
void ReportPeakMemory(const std::string& name,
                      const std::function<std::unique_ptr<TemporalHead>()>& make,
                      const std::vector<int64_t>& shape) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    const FeatureDump dump = RandomDump(shape);
    auto head = make();
    const int64_t load_kb = ReadStatusKb("VmHWM:");
    { std::ofstream("/proc/self/clear_refs") << "5"; }
    WindowRules rules;
    rules.length = 5;
    for (int64_t key = 0; key < dump.frames(); ++key) {
      EstimateKeyframe(*head, dump, key, rules, TranslationMode::kLearnRefine,
                       PinholeIntrinsics{1000, 1000, 320, 240});
    }
    const int64_t run_kb = ReadStatusKb("VmHWM:");
    std::printf("peak memory %-28s load %7.1f MiB   run (L=5, 5 objects, after load) %7.1f MiB\n",
                name.c_str(), static_cast<double>(load_kb) / 1024.0,
                static_cast<double>(run_kb) / 1024.0);
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace
}  // namespace posebench::nets

int main(int argc, char** argv) {
  using namespace posebench::nets;
  std::printf("SIMD: default path %s (cpu avx2+fma: %s, POSEBENCH_SIMD=%s)\n",
              SimdPathName(ActiveSimdPath()), SimdPathSupported(SimdPath::kAvx2Fma) ? "yes" : "no",
              std::getenv("POSEBENCH_SIMD") ? std::getenv("POSEBENCH_SIMD") : "unset");
  bool memory = true;
  for (int i = 1; i < argc; ++i) memory = memory && std::string(argv[i]) != "--no_memory";
  if (memory) {
    ReportPeakMemory("transformer D=768", [] { return Transformer(768, 1); }, {768});
    ReportPeakMemory("transformer D=1536", [] { return Transformer(1536, 1); }, {1536});
    ReportPeakMemory("convgru C=512 S=12 h=64,64", [] { return ConvGruHead(1); }, {512, 12, 12});
  }
  const double peak = MeasureAvx2PeakGflops(0.5);
  std::printf("measured AVX2 FMA peak, one core: %.1f GFLOP/s (x2 cores: %.1f)\n", peak, 2 * peak);
  Register();
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) != "--no_memory") args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
