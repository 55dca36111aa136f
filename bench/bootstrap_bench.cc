// What the bootstrap intervals add to scoring (eval/bootstrap.h, docs/statistics.md): Summarize
// of the 2949 YCB-Video keyframes' instances with 1000 resamples of blocks (the default) and of
// instances (the most units), at 1 and 2 threads, against Summarize without intervals (the
// reference in the same binary: the added time is the difference). The instances are the real
// keyframes' PoseCNN detections (one per class and frame, from $POSEBENCH_DATA's
// results_PoseCNN_RSS2018, as the evaluation benchmark's stand-in ground truth), with errors from
// a fixed-seed generator (the resample cost does not depend on the values). A last benchmark
// re-sorts each resample (VocapAuc over the expanded instances, ALL row, ADD only): what the
// closed form avoids.
#include <benchmark/benchmark.h>

#include <iostream>
#include <map>
#include <random>
#include <set>

#include "eval/summary.h"
#include "loaders/dataset/dataset.h"
#include "loaders/dumps/result_dump.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

const std::vector<InstanceRecord>* Instances() {
  static const std::vector<InstanceRecord> instances = [] {
    std::vector<InstanceRecord> out;
    const std::optional<std::string> ycbv = testing_support::RealYcbvDir();
    if (!ycbv) return out;
    const std::vector<FrameId> keyframes = ReadFrameList(*ycbv + "/image_sets/keyframe.txt");
    const auto dump = OpenPoseCnnDump(*ycbv + "/results_PoseCNN_RSS2018", "poses", keyframes);
    std::mt19937_64 rng(1);
    for (const FrameId& id : keyframes) {
      std::set<int> seen;
      for (const Estimate& e : dump->Read(id).estimates) {
        if (!seen.insert(e.class_index).second) continue;
        InstanceRecord r;
        r.frame = id;
        r.object = "class_" + std::to_string(e.class_index);
        r.class_index = e.class_index;
        r.status = InstanceStatus::kMatched;
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        r.errors.add = 0.15 * u;
        r.errors.adds = 0.05 * u;
        out.push_back(r);
      }
    }
    std::cerr << out.size() << " instances of " << keyframes.size() << " keyframes\n";
    return out;
  }();
  return &instances;
}

// Args: resamples, unit (0 block, 1 instance), threads.
void BM_Summarize2949Keyframes(benchmark::State& state) {
  const std::vector<InstanceRecord>& instances = *Instances();
  if (instances.empty()) {
    state.SkipWithError("no $POSEBENCH_DATA/ycbv (the keyframe list and PoseCNN results)");
    return;
  }
  SummaryOptions options;
  options.bootstrap.resamples = static_cast<int>(state.range(0));
  options.bootstrap.unit = state.range(1) == 0 ? BootstrapUnit::kBlock : BootstrapUnit::kInstance;
  options.bootstrap.threads = static_cast<int>(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(Summarize(instances, options));
  state.counters["instances"] = static_cast<double>(instances.size());
}
BENCHMARK(BM_Summarize2949Keyframes)
    ->ArgNames({"B", "instance_unit", "threads"})
    ->Args({0, 0, 1})
    ->Args({1000, 0, 1})
    ->Args({1000, 0, 2})
    ->Args({1000, 1, 1})
    ->Args({1000, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The sort-based alternative: 1000 resamples of blocks, each expanded and scored by VocapAuc.
void BM_ResortResamplesAllRowAdd(benchmark::State& state) {
  const std::vector<InstanceRecord>& instances = *Instances();
  if (instances.empty()) {
    state.SkipWithError("no $POSEBENCH_DATA/ycbv");
    return;
  }
  SummaryOptions options;
  std::map<UnitKey, std::vector<double>> by_unit;
  for (const InstanceRecord& r : instances) {
    by_unit[UnitOf(r.frame.scene, r.frame.frame, r.class_index, 0, options.bootstrap)].push_back(
        r.errors.add);
  }
  std::vector<std::vector<double>> units;
  for (auto& [key, d] : by_unit) units.push_back(d);
  for (auto _ : state) {
    double total = 0.0;
    for (int b = 0; b < 1000; ++b) {
      std::vector<double> d;
      for (uint32_t i : ResampleIndices(1, RowKey("ALL"), b, units.size())) {
        d.insert(d.end(), units[i].begin(), units[i].end());
      }
      total += VocapAuc(d);
    }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_ResortResamplesAllRowAdd)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace posebench

BENCHMARK_MAIN();
