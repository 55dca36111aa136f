// Readers of other methods' result files ("dumps"), one frame at a time. The predictor interface
// (baselines/) wraps these; evaluation asks a dump for a frame's estimates.
//
// Thread safety: Read() may be called from several threads at once.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/frame.h"

namespace posebench {

class ResultDump {
 public:
  virtual ~ResultDump() = default;
  // The file that holds the frame's estimates (for messages); empty when none is expected.
  virtual std::string PathFor(const FrameId& id) const = 0;
  // Whether the dump has a result for the frame (the file exists / the CSV lists the image).
  virtual bool Has(const FrameId& id) const = 0;
  // The frame's estimates, every row kept (an invalid pose stays, flagged in Estimate::pose).
  // Throws InputError naming the file and the variable or line and what was expected.
  virtual FrameEstimates Read(const FrameId& id) const = 0;
};

// PoseCNN RSS2018: DIR/%06d.mat, named by the 0-based position of the frame in `keyframes` (the
// dataset's image_sets/keyframe.txt). `rois` N x 7 [batch, cls, x1, y1, x2, y2, score] gives
// class and score; `variable` (poses | poses_icp | poses_refined) gives N x 7
// [qw qx qy qz tx ty tz] (quaternions normalised on use).
std::unique_ptr<ResultDump> OpenPoseCnnDump(const std::string& dir, const std::string& variable,
                                            std::vector<FrameId> keyframes);
// The pose variables a PoseCNN result file holds: poses, poses_icp, poses_refined.
const std::vector<std::string>& PoseCnnVariables();
bool IsPoseCnnVariable(const std::string& name);

// DenseFusion format: DIR/%04d.mat with `poses` N x 7, row k belonging to row k of the PoseCNN
// `rois` of the same keyframe (ROIS_DIR/%06d.mat), which give the class and the score.
std::unique_ptr<ResultDump> OpenDenseFusionDump(const std::string& dir, const std::string& rois_dir,
                                                std::vector<FrameId> keyframes);

// BOP19 CSV: scene_id,im_id,obj_id,score,R,t,time (R row-major, t in mm -> metres here).
// The whole file is read and checked when opened.
std::unique_ptr<ResultDump> OpenBopCsvDump(const std::string& path);

// VideoPose output: DIR/%04d.mat per keyframe: `poses` T x 9 x 7 (the window; the last of the T
// rows is the keyframe), `poses_posecnn` 9 x 7, `filenames` 'SSSS/FFFFFF', `cls_indices` 1 x 9
// (-1 padding). The keyframe's estimates are the last window row of each valid slot.
std::unique_ptr<ResultDump> OpenVideoPoseDump(const std::string& dir,
                                              std::vector<FrameId> keyframes);

}  // namespace posebench
