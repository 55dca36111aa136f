// Readers of other methods' result files ("dumps"), one frame at a time. The predictor interface
// (baselines/) wraps these; evaluation asks a dump for a frame's estimates.
//
// Thread safety: Read() may be called from several threads at once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/frame.h"
#include "core/object_classes.h"

namespace posebench {

class ResultDump {
 public:
  virtual ~ResultDump() = default;
  // The file that holds the frame's estimates (for messages); empty when none is expected.
  virtual std::string PathFor(const FrameId& id) const = 0;
  // Whether the dump has a result for the frame (the file exists / the CSV lists the image).
  virtual bool Has(const FrameId& id) const = 0;
  // Why there is no result for a frame that Has() rejects, for messages: e.g. that the frame is
  // not in the keyframe list the dump's files are named by (naming the list). Empty when there
  // is nothing to add to "no result" (the file is simply absent).
  virtual std::string MissingReason(const FrameId& /*id*/) const { return {}; }
  // The frame's estimates, every row kept (an invalid pose stays, flagged in Estimate::pose).
  // Throws InputError naming the file and the variable or line and what was expected.
  virtual FrameEstimates Read(const FrameId& id) const = 0;
  // Has(id) ? Read(id) : nullopt, which a dump may do with fewer file-system calls (the dumps of
  // one MAT file per keyframe: one open, no stat first); evaluation reads through it.
  virtual std::optional<FrameEstimates> ReadIfPresent(const FrameId& id) const {
    if (!Has(id)) return std::nullopt;
    return Read(id);
  }
};

// The error for a frame `dump` has no result for, as evaluation and the dump predictors raise it:
// naming the file that would hold it (or `fallback`, the dump itself, when no file can: a frame
// outside the keyframe list the files are named by), `statement` ("method 'X' has no result for
// frame F"), the dump's reason when it has one, and `hint` (what the user can do).
inline InputError MissingResultError(const ResultDump& dump, const FrameId& id,
                                     const std::string& fallback, const std::string& statement,
                                     const std::string& hint) {
  const std::string path = dump.PathFor(id);
  const std::string reason = dump.MissingReason(id);
  return InputError(path.empty() ? fallback : path, "",
                    statement + (reason.empty() ? "" : ": " + reason) + " (" + hint + ")");
}

// The readers of dumps named by keyframe index take the keyframe list and, for messages, the file
// it was read from (`keyframe_list`, default kKeyframeListName).
inline constexpr const char* kKeyframeListName = "image_sets/keyframe.txt";

// PoseCNN RSS2018: DIR/%06d.mat, named by the 0-based position of the frame in `keyframes` (the
// dataset's image_sets/keyframe.txt). `rois` N x 7 [batch, cls, x1, y1, x2, y2, score] gives
// class and score; `variable` (poses | poses_icp | poses_refined) gives N x 7
// [qw qx qy qz tx ty tz] (quaternions normalised on use).
std::unique_ptr<ResultDump> OpenPoseCnnDump(const std::string& dir, const std::string& variable,
                                            std::vector<FrameId> keyframes,
                                            const std::string& keyframe_list = kKeyframeListName);
// The pose variables a PoseCNN result file holds: poses, poses_icp, poses_refined.
const std::vector<std::string>& PoseCnnVariables();
bool IsPoseCnnVariable(const std::string& name);

// DenseFusion format: DIR/%04d.mat with `poses` N x 7, row k belonging to row k of the PoseCNN
// `rois` of the same keyframe (ROIS_DIR/%06d.mat), which give the class and the score.
std::unique_ptr<ResultDump> OpenDenseFusionDump(
    const std::string& dir, const std::string& rois_dir, std::vector<FrameId> keyframes,
    const std::string& keyframe_list = kKeyframeListName);

// BOP19 CSV: scene_id,im_id,obj_id,score,R,t,time (R row-major, t in mm -> metres here).
// The whole file is read and checked when opened. R is used as stored unless `rotations` says
// kNearestRotation (loaders/dumps/bop_csv_dump.h).
std::unique_ptr<ResultDump> OpenBopCsvDump(const std::string& path,
                                           RotationMode rotations = RotationMode::kAsStored);

// VideoPose output: DIR/%04d.mat per keyframe: `poses` T x 9 x 7 (the window; the last of the T
// rows is the keyframe), `poses_posecnn` 9 x 7, `filenames` 'SSSS/FFFFFF', `cls_indices` 1 x 9
// (-1 padding). The keyframe's estimates are the last window row of each valid slot.
std::unique_ptr<ResultDump> OpenVideoPoseDump(const std::string& dir,
                                              std::vector<FrameId> keyframes,
                                              const std::string& keyframe_list = kKeyframeListName);

// PoseRBPF (NVlabs/PoseRBPF) per-frame output, pose_rbpf.py save_results_mat():
// DIR/SSSS_FFFFFF.mat (video id, image id) with `rois` N x 7 [batch, cls, x1, y1, x2, y2, score]
// and `poses` N x 7 [qw qx qy qz tx ty tz] (metres), one row per tracked instance. `cls` is the
// 0-based position of the object in the run's object list (cfg.TEST.OBJECTS), given here as
// `objects` (class names); empty: every class in class order (class index = cls + 1). The score
// is the filter's similarity (max_sim_all). docs/formats-poserbpf.md.
std::unique_ptr<ResultDump> OpenPoseRbpfMatDump(const std::string& dir,
                                                const ObjectClasses& classes,
                                                const std::vector<std::string>& objects = {});

// PoseRBPF per-object logs, pose_rbpf.py save_log(): Pose_<obj>_seq<k>.txt (PATH is one such file
// or a folder searched recursively; Pose_GT_* files are skipped), lines
// "<obj> <SSSS/FFFFFF> tx ty tz qw qx qy qz" (translation first, metres; quaternion w-first,
// normalised on use). <obj> is a class name of `classes`; the log has no score (1 is used). A
// frame of a video that any log covers has a result (objects without a line there are misses).
// Every file is read and checked when opened.
std::unique_ptr<ResultDump> OpenPoseRbpfLogDump(const std::string& path,
                                                const ObjectClasses& classes);

}  // namespace posebench
