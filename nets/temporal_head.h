// A temporal head over a feature dump (the transformer or the ConvGRU), chosen from the weights'
// metadata "model" (or, without it, from the keys), and the per-keyframe estimation shared by
// the predictors, the benchmark and the demo.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nets/feature_dump.h"
#include "nets/regressor.h"
#include "nets/safetensors.h"
#include "nets/windows.h"

namespace posebench::nets {

enum class HeadKind { kTransformer, kConvGru };
const char* HeadKindName(HeadKind kind);  // "videopose_transformer" / "convgru"

struct HeadOptions {
  int n_head = 0;  // transformer: 0 = the weights' metadata
  int threads = 0;
};

class TemporalHead {
 public:
  virtual ~TemporalHead() = default;
  virtual HeadKind kind() const = 0;
  // The per-object feature shape the dump must have: [D] or [C, S, S].
  virtual std::vector<int64_t> FeatureShape() const = 0;
  // Longest window the weights allow (the transformer's position table); -1 = any.
  virtual int64_t MaxLength() const = 0;
  // Regressor outputs for `windows` of equal length.
  virtual void Run(const FeatureDump& dump, const std::vector<const ObjectWindow*>& windows,
                   PoseOutput* out) = 0;
  // Sliding-window reuse (the transformer's per-frame encodings): a new sequence drops the
  // cache; frames before `frame_index` are not needed any more.
  virtual void BeginSequence() {}
  virtual void Forget(int64_t /*frame_index*/) {}
  virtual int64_t CachedFrames() const { return 0; }
  // Multiply-adds of one object-window of `length` (for GFLOP/s).
  virtual int64_t MacsPerWindow(int64_t length) const = 0;
};

// Loads the head the weights describe; `expected` (if given) must match. InputError naming the
// file for unknown models or inconsistent weights.
std::unique_ptr<TemporalHead> LoadHead(const std::string& weights_path, const HeadOptions& options,
                                       const HeadKind* expected);
std::unique_ptr<TemporalHead> LoadHead(const SafetensorsFile& weights, const HeadOptions& options,
                                       const HeadKind* expected);

// The rotation of a raw quaternion (normalised; an all-zero one gives the identity).
std::array<double, 4> NormalisedQuaternion(const std::array<float, 4>& q_raw_wxyz);

enum class TranslationMode {
  kLearnRefine,  // get_updated_pos: (dx, dy, z) decoded with the keyframe box (official default)
  kAbsolute,     // the regressor outputs (Tx, Ty, Tz) directly (trained without learn_refine)
};

struct HeadEstimate {
  int64_t class_id = 0;
  std::array<double, 4> q_wxyz{};
  std::array<double, 3> t_m{};
};

struct KeyframeResult {
  std::vector<HeadEstimate> estimates;
  std::vector<int64_t> missed;  // classes without an estimate (window rule)
};

// Every object of dump frame index `key`: windows (WindowRules), the head, the decoding.
KeyframeResult EstimateKeyframe(TemporalHead& head, const FeatureDump& dump, int64_t key,
                                const WindowRules& rules, TranslationMode translation,
                                const PinholeIntrinsics& intrinsics);

// Checks that the dump's per-object features fit the head: InputError naming the dump.
void CheckDumpFitsHead(const FeatureDump& dump, const TemporalHead& head);

}  // namespace posebench::nets
