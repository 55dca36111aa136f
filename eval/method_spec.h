// The --method argument: NAME=FORMAT:PATH[:OPTION], e.g.
//   PoseCNN=posecnn:results_PoseCNN_RSS2018            (`poses`, the paper's PoseCNN numbers)
//   PoseCNN+ICP=posecnn:results_PoseCNN_RSS2018:poses_icp
//   DenseFusion=densefusion:results_DF:rois=results_PoseCNN_RSS2018
//   MegaPose=bop:results/megapose_ycbv-test.csv
//   VideoPose=videopose:results_videopose
//   PoseRBPF=poserbpf:output/ycb_video/rgbd[:objects=002_master_chef_can,...]   (SSSS_FFFFFF.mat)
//   PoseRBPF=poserbpf-log:logs                          (Pose_<obj>_seq<k>.txt, file or folder)
// PATHs are relative to the working directory. docs/evaluate.md lists every format.
#pragma once

#include <string>
#include <vector>

#include "eval/evaluate.h"

namespace posebench {

struct MethodSpec {
  std::string name;
  std::string format;  // posecnn | densefusion | bop | videopose | poserbpf | poserbpf-log
  std::string path;
  // posecnn: variable; densefusion: rois folder; poserbpf: the run's object list (comma-separated
  // names); empty when not given
  std::string option;
  std::string text;  // as given
};

std::vector<std::string> MethodFormats();
// UsageError naming the spec and what was expected.
MethodSpec ParseMethodSpec(const std::string& text);
// Opens the reader of the spec's format against the dataset's keyframe list. A densefusion spec
// without rois= uses ROOT/results_PoseCNN_RSS2018 when that folder exists. `rotations` applies to
// formats that store rotation matrices (bop). `source` says how the user gave the spec, so that
// each layer's errors name its own flags: evaluate's `--method NAME=FORMAT:PATH[:OPTION]`, or a
// dump predictor's `--set path=`, `--set rois=` (predict, ablate).
enum class MethodSpecSource { kMethodFlag, kPredictorSettings };
MethodInput OpenMethod(const MethodSpec& spec, const Dataset& dataset,
                       RotationMode rotations = RotationMode::kAsStored,
                       MethodSpecSource source = MethodSpecSource::kMethodFlag);

}  // namespace posebench
