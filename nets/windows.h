// Windows and tracks as the official VideoPose dataloader builds them (dataloader.py
// get_video_list, get_common_objects); docs/feature-dump.md names every rule.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "nets/feature_dump.h"

namespace posebench::nets {

struct WindowRules {
  int64_t length = 1;  // L
  int64_t step = 1;    // s
  // false (official): an object is estimated only when it has a usable box in every frame of
  // the window; true: the window keeps the frames where it has one (shorter windows).
  bool present_frames_only = false;
  double image_width = 640.0;
  double image_height = 480.0;
};

// Frame ids of the window of frame t: range(max(first, t - L·s), t + 1, s), its last L kept,
// padded at the front by repeating its first frame. `first` is the sequence's first frame id
// (YCB-Video: 1). Where t - L·s < first the range starts at the first frame >= first that is
// congruent to t modulo s, so the window always ends at t (the official range(1, ...) misses t
// when (t - 1) mod s != 0).
std::vector<int64_t> WindowFrameIds(int64_t t, int64_t length, int64_t step, int64_t first);

// get_common_objects: inside the image (0 <= x1, 0 <= y1, x2 <= width, y2 <= height) and wider
// and taller than 2 px.
bool UsableBox(const std::array<float, 4>& box_xyxy, double width, double height);

// One object (track = class) at one keyframe.
struct ObjectWindow {
  int64_t class_id = 0;
  std::vector<int64_t> frames;  // dump frame indices, oldest first (repeats at the front)
  std::vector<int64_t> slots;   // the object's slot in each of those frames
  std::array<float, 4> key_box{};
};

struct KeyframeWindows {
  std::vector<ObjectWindow> windows;  // in slot order of the keyframe
  std::vector<int64_t> missed;        // classes at the keyframe that get no estimate
};

// Every object of dump frame index `key` (objects with a usable box there). A window frame the
// dump lacks is an InputError naming the dump and the frame id (a dump holds every frame).
KeyframeWindows BuildWindows(const FeatureDump& dump, int64_t key, const WindowRules& rules);

}  // namespace posebench::nets
