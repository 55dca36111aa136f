// One frame's ROI features read from a YCB-Video dataset (colour, and depth with depth=concat),
// and a sequence of them assembled into the heads' feature dump (docs/feature-dump.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/frame.h"
#include "features/extractor.h"
#include "loaders/dataset/dataset.h"
#include "nets/feature_dump.h"

namespace posebench::features {

struct RoiBox {
  int64_t class_id = 0;         // 1-based
  std::array<float, 4> xyxy{};  // pixels
  double score = 1.0;
};

struct FrameFeatures {
  int64_t frame_id = 0;
  std::vector<int64_t> classes;
  std::vector<std::array<float, 4>> boxes;  // as given (the padding is not stored)
  std::vector<float> features;              // [objects · size]
  std::vector<int64_t> shape;               // per object
  int64_t dropped = 0;  // boxes of a class already present (a dump holds a class once a frame)
};

// Reads `id`'s -color.png (and -depth.png / factor_depth of its -meta.mat with depth=concat)
// from the YCB-Video layout at dataset.root() and runs the extractor on `rois`, one per class:
// the highest score wins (ties: the first).
FrameFeatures ExtractFrame(FeatureExtractor& extractor, const Dataset& dataset, const FrameId& id,
                           const std::vector<RoiBox>& rois);

// A sequence's frames (increasing frame ids) as a dump: slots = the most objects in a frame,
// padding class -1; metadata backbone, box_source. Frames of differing per-object shapes are a
// broken invariant (one network).
nets::FeatureDump AssembleDump(const std::vector<FrameFeatures>& frames,
                               const std::vector<int64_t>& shape, const std::string& backbone,
                               const std::string& box_source);

}  // namespace posebench::features
