// The YCB-Video layout, as the dataset is distributed (OpenYcbvDataset below):
//   ROOT/image_sets/keyframe.txt        the 2949 test keyframes, "SSSS/FFFFFF" per line
//   ROOT/classes.txt or ROOT/image_sets/classes.txt   line k = name of class k
//   ROOT/data/SSSS/FFFFFF-meta.mat      ground truth (loaders/ycbv/ycbv_meta.h)
//   ROOT/data/SSSS/FFFFFF-{color,depth,label}.png, -box.txt   (loaders/images/ycbv_images.h,
//   box_file.h) ROOT/models/<name>/points.xyz       model points, metres
// Format details: docs/formats-ycbv.md.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/frame.h"
#include "core/rigid3.h"
#include "loaders/dataset/dataset.h"

namespace posebench {

// Throws InputError when ROOT does not look like the layout (naming what is missing).
// `rotations`: ground-truth rotation matrices are used as stored (the toolbox's and bop_toolkit's
// convention, default) or replaced by the nearest rotation (core/rigid3.h); a matrix that is not
// a rotation within kRotationTolerance is an InputError either way.
std::unique_ptr<Dataset> OpenYcbvDataset(const std::string& root,
                                         RotationMode rotations = RotationMode::kAsStored);

// ROOT/data/SSSS/FFFFFF<suffix>, suffix e.g. "-meta.mat", "-color.png", "-box.txt".
std::string YcbvFramePath(const std::string& root, const FrameId& id, std::string_view suffix);
// ROOT/models/<name>/points.xyz
std::string YcbvPointsPath(const std::string& root, std::string_view object_name);

}  // namespace posebench
