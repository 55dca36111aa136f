// The YCB-Video layout, as the dataset is distributed (OpenYcbvDataset in loaders/dataset.h):
//   ROOT/image_sets/keyframe.txt        the 2949 test keyframes, "SSSS/FFFFFF" per line
//   ROOT/classes.txt or ROOT/image_sets/classes.txt   line k = name of class k
//   ROOT/data/SSSS/FFFFFF-meta.mat      ground truth (loaders/ycbv_meta.h)
//   ROOT/data/SSSS/FFFFFF-{color,depth,label}.png, -box.txt   (loaders/ycbv_images.h, box_file.h)
//   ROOT/models/<name>/points.xyz       model points, metres
// Format details: docs/formats-ycbv.md.
#pragma once

#include <string>
#include <string_view>

#include "core/frame.h"

namespace posebench {

// ROOT/data/SSSS/FFFFFF<suffix>, suffix e.g. "-meta.mat", "-color.png", "-box.txt".
std::string YcbvFramePath(const std::string& root, const FrameId& id, std::string_view suffix);
// ROOT/models/<name>/points.xyz
std::string YcbvPointsPath(const std::string& root, std::string_view object_name);

}  // namespace posebench
