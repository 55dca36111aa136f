// The feature dump (docs/feature-dump.md): one safetensors file per sequence, written by the
// user's backbone code, read by the network predictors.
//   frame_ids  I64 [F]            every frame, strictly increasing (time order)
//   class_ids  I64 [F, N]         1-based YCB-Video class per slot, -1 = padding
//   boxes      F32 [F, N, 4]      x1, y1, x2, y2 pixels: the boxes the features were cropped with
//   features   F32 [F, N, D]      (transformer) or [F, N, C, S, S] (ConvGRU)
//   metadata   backbone, box_source (required), anything else is kept
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace posebench::nets {

struct FeatureDump {
  std::string path;
  std::vector<int64_t> frame_ids;      // [F]
  int64_t slots = 0;                   // N
  std::vector<int64_t> class_ids;      // [F·N]
  std::vector<float> boxes;            // [F·N·4]
  std::vector<int64_t> feature_shape;  // per object: [D] or [C, S, S]
  std::vector<float> features;         // [F·N·FeatureSize()]
  std::map<std::string, std::string> metadata;

  int64_t frames() const { return static_cast<int64_t>(frame_ids.size()); }
  int64_t FeatureSize() const;
  const float* Feature(int64_t frame, int64_t slot) const {
    return features.data() + (frame * slots + slot) * FeatureSize();
  }
  int64_t ClassAt(int64_t frame, int64_t slot) const { return class_ids[frame * slots + slot]; }
  std::array<float, 4> BoxAt(int64_t frame, int64_t slot) const;
  // Index of `frame_id` in frame_ids, or -1.
  int64_t IndexOf(int64_t frame_id) const;
  // The slot of `class_id` in frame index `frame`, or -1.
  int64_t SlotOf(int64_t frame, int64_t class_id) const;
};

// Reads and validates a dump: InputError naming the file and the tensor for a missing tensor,
// a wrong dtype or shape, frame ids out of order, a class twice in one frame, a class id < -1,
// or missing metadata.
FeatureDump ReadFeatureDump(const std::string& path);

// Writes a dump (tests, the demo's synthetic dump) atomically.
void WriteFeatureDump(const FeatureDump& dump, const std::string& path);
// A dump folder holds one file per sequence: "<folder>/<scene, 4 digits>.safetensors".
std::string FeatureDumpPath(const std::string& folder, int scene);

}  // namespace posebench::nets
