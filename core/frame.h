// Frames, ground-truth instances and estimates: the vocabulary shared by loaders, metrics,
// predictors and evaluation.
#pragma once

#include <compare>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"

namespace posebench {

// A frame of a video: YCB-Video "SSSS/FFFFFF" (scene 48, frame 1 -> "0048/000001"); BOP
// scene_id / im_id map to the same numbers.
struct FrameId {
  int scene = 0;
  int frame = 0;
  auto operator<=>(const FrameId&) const = default;
  std::string ToString() const;  // "0048/000001"
  // Parses "SSSS/FFFFFF" (digits, any width); nullopt otherwise.
  static std::optional<FrameId> Parse(std::string_view text);
};

struct GtInstance {
  int class_index = 0;  // 1-based, ObjectClasses
  Rigid3 cam_from_model;
  // Share of the instance's pixels that are visible (1 = unoccluded), when the dataset says;
  // negative when unknown.
  double visible_fraction = -1.0;
};

struct FrameGt {
  FrameId id;
  Intrinsics intrinsics;
  std::vector<GtInstance> instances;
};

struct Estimate {
  int class_index = 0;
  PoseOrDefect pose;  // an invalid pose is kept (and counted as a failure), never dropped
  double score = 1.0;
  // Where it came from, for error messages and reports: "results/000012.mat row 3".
  std::string origin;
};

struct FrameEstimates {
  FrameId id;
  std::vector<Estimate> estimates;
};

}  // namespace posebench
