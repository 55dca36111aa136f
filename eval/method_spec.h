// The --method argument: NAME=FORMAT:PATH[:OPTION], e.g.
//   PoseCNN=posecnn:results_PoseCNN_RSS2018            (`poses`, the paper's PoseCNN numbers)
//   PoseCNN+ICP=posecnn:results_PoseCNN_RSS2018:poses_icp
//   DenseFusion=densefusion:results_DF:rois=results_PoseCNN_RSS2018
//   MegaPose=bop:results/megapose_ycbv-test.csv
//   VideoPose=videopose:results_videopose
// PATHs are relative to the working directory. docs/evaluate.md lists every format.
#pragma once

#include <string>
#include <vector>

#include "eval/evaluate.h"

namespace posebench {

struct MethodSpec {
  std::string name;
  std::string format;  // posecnn | densefusion | bop | videopose
  std::string path;
  std::string option;  // posecnn: variable; densefusion: rois folder; empty when not given
  std::string text;    // as given
};

std::vector<std::string> MethodFormats();
// UsageError naming the spec and what was expected.
MethodSpec ParseMethodSpec(const std::string& text);
// Opens the reader of the spec's format against the dataset's keyframe list. A densefusion spec
// without rois= uses ROOT/results_PoseCNN_RSS2018 when that folder exists.
MethodInput OpenMethod(const MethodSpec& spec, const Dataset& dataset);

}  // namespace posebench
