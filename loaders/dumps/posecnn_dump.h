// Internal to loaders/: pieces the PoseCNN, DenseFusion and VideoPose dump readers share. The
// public interface is loaders/dumps/result_dump.h.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/frame.h"
#include "loaders/dumps/result_dump.h"

namespace posebench {

class MatFile;

// 0-based positions of frames in a keyframe list (the first occurrence wins).
// `source` names the list's file, for messages.
class KeyframeIndex {
 public:
  KeyframeIndex(const std::vector<FrameId>& keyframes, std::string source);
  std::optional<size_t> Find(const FrameId& id) const;
  // "frame F is not in the keyframe list SOURCE, whose 0-based positions name the result files".
  std::string NotListedMessage(const FrameId& id) const;
  // InputError for a frame that is not in the list (`what` names the dump).
  size_t Get(const FrameId& id, const std::string& what) const;

 private:
  std::map<FrameId, size_t> index_;
  std::string source_;
};

// A dump with one MAT file per keyframe, DIR/<0-based keyframe index, `digits` wide>.mat
// (PoseCNN: 6 digits; DenseFusion and VideoPose: 4). Derived classes implement ReadFile().
class KeyframeFileDump : public ResultDump {
 public:
  KeyframeFileDump(std::string dir, int digits, const std::vector<FrameId>& keyframes,
                   std::string keyframe_list)
      : dir_(std::move(dir)), digits_(digits), index_(keyframes, std::move(keyframe_list)) {}
  std::string PathFor(const FrameId& id) const override;
  bool Has(const FrameId& id) const override;
  // For a frame that is not in the keyframe list: KeyframeIndex::NotListedMessage.
  std::string MissingReason(const FrameId& id) const override;
  // InputError for a frame that is not in the keyframe list; ReadFile of its file otherwise.
  FrameEstimates Read(const FrameId& id) const override;
  // nullopt for a frame that is not in the keyframe list or whose file is absent (one open).
  std::optional<FrameEstimates> ReadIfPresent(const FrameId& id) const override;

 protected:
  // The estimates of keyframe `id` from its open file (file.path() = PathFor(id)).
  virtual FrameEstimates ReadFile(MatFile& file, const FrameId& id) const = 0;
  // The frame's keyframe index; InputError for a frame that is not in the keyframe list.
  size_t IndexOf(const FrameId& id) const { return index_.Get(id, dir_); }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  int digits_;
  KeyframeIndex index_;
};

// One row of PoseCNN's `rois` [batch, cls, x1, y1, x2, y2, score].
struct PoseCnnRoi {
  int class_index = 0;
  double score = 0.0;
};

// `rois`: N x 7 (single or double; 0 x 7 or empty for no detections). Column 2 must be an
// integer class >= 1, column 7 a finite score; InputError naming the file, 'rois' and the row.
std::vector<PoseCnnRoi> ReadPoseCnnRois(MatFile& file);

// `name`: rows x 7 [qw qx qy qz tx ty tz] (single or double; empty allowed when rows = 0), the
// row count must be `rows` (`rows_source` says where that count comes from, for the message).
// Returns the poses, non-finite or zero quaternions kept as defects.
std::vector<PoseOrDefect> ReadQuaternionPoseRows(MatFile& file, const std::string& name,
                                                 size_t rows, const std::string& rows_source);

// One estimate per roi (class and score from the roi, the pose of the same row); origin
// "<path> row R" (1-based). rois and poses have the same length.
FrameEstimates EstimatesFromRois(const FrameId& id, const std::string& path,
                                 const std::vector<PoseCnnRoi>& rois,
                                 const std::vector<PoseOrDefect>& poses);

// One VideoPose output file (loaders/dumps/videopose_dump.cc) of keyframe `id`.
FrameEstimates ReadVideoPoseFile(MatFile& file, const FrameId& id);
// One PoseRBPF per-frame file (loaders/dumps/poserbpf_dump.cc); run_classes[cls] is the 1-based
// class of the 0-based position cls in column 2 of `rois`, `objects_source` says where that list
// came from (for messages).
FrameEstimates ReadPoseRbpfFile(MatFile& file, const FrameId& id,
                                const std::vector<int>& run_classes,
                                const std::string& objects_source);

}  // namespace posebench
