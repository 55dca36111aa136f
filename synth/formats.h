// Writers of the synthetic dataset's files in the real formats (the formats the loaders read:
// docs/synthetic-dataset.md lists them with their variables). Every writer writes atomically.
#pragma once

#include <string>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"
#include "synth/methods.h"
#include "synth/rasterizer.h"
#include "synth/scene.h"

namespace posebench::synth {

// data/SSSS/FFFFFF-meta.mat (uncompressed; the real ones are compressed): poses 3x4xN double,
// cls_indexes Nx1 uint8, intrinsic_matrix 3x3 double, factor_depth 1x1 uint16 (10000),
// rotation_translation_matrix 3x4 double (cam_from_world), center Nx2 double, and, synthetic
// only, visible_fraction Nx1 double, visible_pixels / alone_pixels Nx1 int32.
void WriteMeta(const FrameView& frame, const Intrinsics& intrinsics, const std::string& path);
// data/SSSS/FFFFFF-box.txt: "name x1 y1 x2 y2" per instance, the projected model's bounds.
void WriteBoxes(const FrameView& frame, const std::string& path);
// -depth.png (uint16, z * factor_depth, 0 = nothing), -label.png (uint8 class index, 0 = table
// or background), -color.png (8-bit BGR, flat-shaded class colours) from the rendered buffers.
void WriteImages(const FrameView& frame, const Rasterizer& rasterizer, const std::string& prefix);
// Encodes a 1x1 PNG in memory. OpenCV builds its table of codecs on first use, in a
// function-local static of the (uninstrumented) library; called once before frames are written
// in parallel, the table is built before any worker thread starts, so ThreadSanitizer sees the
// order (it cannot see the library's own guard and reported its first reads as races).
void InitPngEncoder();

// results_PoseCNN_RSS2018/%06d.mat (compressed): rois Nx7 single [0 cls x1 y1 x2 y2 score],
// poses Nx7 single [q_wxyz * signed norm, t], poses_icp Nx7 single (unit quaternions).
void WritePoseCnn(const PoseCnnFrame& frame, const std::string& path);
// results_DenseFusion/%04d.mat (uncompressed): poses Nx7 double, row k for PoseCNN roi k.
void WriteDenseFusion(const std::vector<Rigid3>& poses, const std::string& path);
// results_VideoPose/%04d.mat (uncompressed): poses Tx9x7 double (window, oldest first, the
// keyframe last; unused slots zero), poses_posecnn 9x7 double (the PoseCNN `poses` rows),
// filenames 1xT cell of 'SSSS/FFFFFF' (the window's frames), cls_indices 1x9 double (-1 padding).
void WriteVideoPose(const std::vector<FrameId>& window, const PoseCnnFrame& keyframe_posecnn,
                    const std::vector<std::vector<Rigid3>>& poses, const std::string& path);
// BOP19 CSV rows "scene_id,im_id,obj_id,score,R,t,time" (R row-major, t in mm), no header.
std::string BopCsvRows(const FrameId& id, const std::vector<SimEstimate>& estimates, double time_s);
inline constexpr const char* kBopCsvHeader = "scene_id,im_id,obj_id,score,R,t,time\n";

// [qw qx qy qz tx ty tz] with a unit quaternion, w >= 0.
std::array<double, 7> PoseRow(const Rigid3& pose);

}  // namespace posebench::synth
