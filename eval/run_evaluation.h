// The evaluation that `posebench evaluate` runs, from a request as the CLI and the Python module
// (posebench.evaluate) take it: method specs, the frame list, the dataset's layout.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "eval/bop19_vsd.h"
#include "eval/evaluate.h"
#include "loaders/open_dataset.h"

namespace posebench {

struct EvaluateRequest {
  std::string dataset;
  std::string layout = "auto";
  std::string frames;  // empty or "keyframes": the dataset's default frames
  std::vector<std::string> methods;
  std::string symmetric = "densefusion";
  std::string duplicates = "highest-score";
  std::string invalid_estimates = "count";
  RotationMode rotations = RotationMode::kAsStored;  // of the dataset and of bop dumps
  std::string shard;  // --shard i/n (docs/sweeps.md); empty: the whole run
  // --metrics: metric families beyond ADD/ADD-S; "bop19" scores every method (each of format bop)
  // as bop_toolkit's eval_bop19_pose.py does (eval/bop19.h) into MethodResult::bop19.
  std::vector<std::string> metrics;
  // --bop-dataset: the BOP dataset's name as bop_toolkit's dataset_params.py knows it (tless,
  // itodd, ...: its test split folder, image width and VSD delta); empty: the root folder's name.
  std::string bop_dataset;
  // --bop-image-width: the image width MSPD is scaled by (x 640 / width); 0: dataset_params.py's
  // im_size of the dataset (BopDatasetParams), else the width of the first target image's file.
  double bop_image_width = 0.0;
  // With --metrics bop19: the reader of the test images' depth that VSD needs (eval/bop19_vsd.h).
  // Set (posebench-vision's evaluate, the Python module through _posebench_vision): VSD is
  // computed and the BOP AR given. Empty (--bop-without-vsd, vsd=False): no VSD, only AR_MSSD and
  // AR_MSPD, and no BOP AR.
  Bop19DepthSource bop_depth;
  // --bop-vsd-delta: VSD's delta in mm; 0: bop_toolkit's vsd_deltas of the dataset
  // (Bop19VsdDelta: 15, itodd 5).
  double bop_vsd_delta = 0.0;
  EvaluateOptions options;
};

// Fills every field of the results file but provenance.command_line (the caller's: the CLI's
// command line, or the Python call). UsageError for options that break a rule (naming the
// options field: the CLI checks them under its flag names first), InputError for bad data.
ResultsFile RunEvaluation(const EvaluateRequest& request);

}  // namespace posebench
