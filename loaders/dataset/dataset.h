// A dataset of annotated video frames: the YCB-Video layout (ROOT/data, ROOT/models,
// ROOT/image_sets, as distributed) or the BOP ycbv layout (ROOT/test/0000SS/scene_gt.json, ...).
// Implementations: loaders/ycbv/ycbv_dataset.cc, loaders/bop/bop_dataset.cc; OpenDataset
// (loaders/open_dataset.h) chooses between them. Evaluation sees only this interface.
//
// Thread safety: every const method may be called from several threads at once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/frame.h"
#include "core/object_classes.h"
#include "loaders/dataset/frame_list.h"

namespace posebench {

class Dataset {
 public:
  virtual ~Dataset() = default;

  virtual const std::string& root() const = 0;
  virtual const char* layout() const = 0;  // "ycbv" or "bop"
  virtual const ObjectClasses& classes() const = 0;

  // YCB-Video: image_sets/keyframe.txt (the 2949 test keyframes). BOP: every annotated frame of
  // the split, in (scene, frame) order.
  virtual std::vector<FrameId> DefaultFrames() const = 0;
  // The dataset's full keyframe list, whose 0-based positions name result files
  // (results_PoseCNN_RSS2018/%06d.mat), whatever subset is evaluated. Empty when the layout has
  // none.
  virtual std::vector<FrameId> KeyframeList() const = 0;
  // The file KeyframeList() was read from (for messages); empty when the layout has none.
  virtual std::string KeyframeListPath() const { return {}; }

  // The file that holds the frame's annotation (for messages), and whether it exists.
  virtual std::string AnnotationPath(const FrameId& id) const = 0;
  virtual bool HasFrame(const FrameId& id) const = 0;
  // The frame numbers present in sequence `scene` (YCB-Video: data/SSSS/FFFFFF-meta.mat; BOP:
  // the im_ids of scene_gt.json), ascending; empty when the sequence is absent. `--frames all`.
  virtual std::vector<int> FrameNumbers(int scene) const = 0;
  // Ground truth of one frame, metres. Throws InputError naming the file and the field.
  virtual FrameGt LoadFrameGt(const FrameId& id) const = 0;
  // HasFrame(id) ? LoadFrameGt(id) : nullopt, which a layout may do with fewer file-system calls
  // (YCB-Video: one open of the -meta.mat, no stat first); evaluation loads through it.
  virtual std::optional<FrameGt> LoadFrameGtIfPresent(const FrameId& id) const {
    if (!HasFrame(id)) return std::nullopt;
    return LoadFrameGt(id);
  }

  // The model's point set in the object frame, metres (YCB-Video: models/<obj>/points.xyz;
  // BOP: the vertices of models_eval/obj_0000XX.ply, or models/ when models_eval is absent).
  virtual std::vector<Eigen::Vector3d> LoadModelPoints(int class_index) const = 0;
  virtual std::string ModelPath(int class_index) const = 0;

  // The classes whose model information declares a symmetry (BOP models_info.json:
  // symmetries_discrete or symmetries_continuous), ascending; nullopt when the dataset has no
  // such information (the YCB-Video layout, or a BOP copy without models_info.json).
  virtual std::optional<std::vector<int>> SymmetricClasses() const { return std::nullopt; }
};

}  // namespace posebench
