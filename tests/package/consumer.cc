// Uses the installed package as a C++ user would: ADD-S on a real model (when a models folder
// is given) and the synthetic dataset written and evaluated in-process.
// Usage: consumer OUT_DIR [YCBV_MODELS_DIR]
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/version.h"
#include "eval/evaluate.h"
#include "eval/method_spec.h"
#include "loaders/models/point_set.h"
#include "loaders/open_dataset.h"
#include "metrics/model_index.h"
#include "synth/synth.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  std::printf("posebench %s\n", posebench::kVersion);
  if (argc > 2) {
    const std::string path = std::string(argv[2]) + "/002_master_chef_can/points.xyz";
    const auto index = posebench::ModelIndex::Create(posebench::ReadPointsXyz(path));
    posebench::Rigid3 gt;
    gt.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
    posebench::Rigid3 est = gt;
    est.translation.x() += 0.01;
    const double adds = index->MeanNearestDistance(gt, est);
    std::printf("ADD-S 002_master_chef_can, 1 cm shift: %.6f m (%zu points)\n", adds,
                index->size());
    if (!(adds > 0.0 && adds <= 0.01)) return 1;
  } else {
    std::printf("ADD-S on a real model: skipped (no POSEBENCH_DATA models folder)\n");
  }
  posebench::synth::SynthOptions options;
  options.num_scenes = 1;
  options.frames_per_scene = 10;
  const std::string root = argv[1];
  const posebench::synth::SynthSummary summary =
      posebench::synth::WriteSyntheticDataset(options, root);
  const std::unique_ptr<posebench::Dataset> dataset = posebench::OpenYcbvDataset(root);
  std::vector<posebench::MethodInput> methods;
  for (const posebench::synth::SynthMethod& m : summary.methods) {
    methods.push_back(
        posebench::OpenMethod(posebench::ParseMethodSpec(m.SpecText(root)), *dataset));
  }
  const posebench::ResultsFile results =
      posebench::Evaluate(*dataset, dataset->DefaultFrames(), methods, {});
  for (const posebench::MethodResult& m : results.methods) {
    const posebench::SummaryRow& all = m.summary.rows.at(posebench::kAllObjects);
    std::printf("%-16s n %lld ADD-S AUC %.2f\n", m.name.c_str(), static_cast<long long>(all.n),
                all.adds_auc);
    if (all.n == 0 || !(all.adds_auc > 0.0)) return 1;
  }
  return results.methods.size() == summary.methods.size() ? 0 : 1;
}
