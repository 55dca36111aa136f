// The synthetic dataset's keyframes in the BOP layout (SynthOptions::bop, `posebench synth
// --bop`): DIR/bop/ is a BOP dataset root of the same scenes, for the BOP19 metrics (VSD needs
// depth images, the scoring scene_gt_info.json's visib_fract and test_targets_bop19.json, MSSD /
// MSPD models_info.json). docs/synthetic-dataset.md, "BOP files", lists the files:
//   bop/models/obj_0000OO.ply, bop/models/models_info.json
//   bop/test/0000SS/{scene_gt,scene_camera,scene_gt_info}.json, bop/test/0000SS/depth/IIIIII.png
//   bop/test_targets_bop19.json
// The depth images are rendered with bop_toolkit's pixel conventions (metrics/depth_render.h),
// and scene_gt_info.json is computed as bop_toolkit's scripts/calc_gt_info.py computes it.
// With `synth --bop-dataset NAME` (BopLayout::For) the same scenes are written in the layout of
// another BOP dataset instead: DIR/NAME/, its test split folder, its image size and object ids.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/camera.h"
#include "loaders/models/mesh.h"
#include "synth/scene.h"

namespace posebench::synth {

inline constexpr const char* kBopDir = "bop";
inline constexpr double kBopDepthScale = 0.1;     // mm per depth PNG unit (as BOP's ycbv)
inline constexpr double kBopGtInfoDelta = 15;     // calc_gt_info.py's delta, mm
inline constexpr double kBopMinVisibFract = 0.1;  // enumerate_test_targets.py's min_visib_fract

// Where and how the BOP files are written.
struct BopLayout {
  std::string dataset;             // dataset_params.py's name; empty: ycbv's layout in bop/
  std::string folder = kBopDir;    // the dataset root under DIR: bop/ or NAME/
  std::string split = "test";      // the test split folder (tless, hb: test_primesense)
  std::string depth_ext = ".png";  // dataset_params.py depth_ext (itodd: .tif, 16-bit)
  int width = kImageWidth;         // the images' size (dataset_params.py im_size)
  int height = kImageHeight;
  std::vector<int> obj_ids;  // obj_id of synthetic class c at [c - 1]; 0: left out
  // The dataset's test scene_ids (dataset_params.py): synthetic scene first_scene + s is scene
  // scene_ids[s], as eval_calc_scores.py counts the targets of those scenes only. Empty: the
  // synthetic scene ids (ycbv).
  std::vector<int> scene_ids;
  int first_scene = 48;
  int SceneId(int synth_scene) const;
  // obj_id of class c, 0 when the class is not an object of the dataset (its instances are
  // rendered into the depth images as clutter, and are in no file).
  int ObjId(int class_index) const;
  // Principal point of the frame's camera in this layout: shifted by half the size difference
  // from 640 x 480, so that the scene stays in the middle of the image.
  Intrinsics Camera(const Intrinsics& k) const;
  // `dataset` empty: ycbv's layout under bop/ (obj_id = class). Otherwise the dataset of
  // FindBopDatasetParams (UsageError for another name): its obj_ids, the last first (class 1 is
  // the dataset's last object, class 2 the one before, ...; classes past its object count are
  // left out), e.g. tless classes 1..21 are obj_ids 30..10, lmo's 8 classes 12, 11, 10, 9, 8, 6,
  // 5, 1. ycbv keeps obj_id = class.
  static BopLayout For(const std::string& dataset);
};

// One keyframe's entries of the scene's JSON files.
struct BopFrame {
  int scene_id = 0;
  int im_id = 0;
  nlohmann::ordered_json gt;        // scene_gt.json value: [{cam_R_m2c, cam_t_m2c, obj_id}]
  nlohmann::ordered_json camera;    // scene_camera.json value: {cam_K, depth_scale}
  nlohmann::ordered_json gt_info;   // scene_gt_info.json value, calc_gt_info.py's fields
  std::vector<int> target_obj_ids;  // objects with visib_fract >= kBopMinVisibFract
};

// Renders the keyframe's depth (the instances and the table) with bop_toolkit's conventions,
// writes bop/test/0000SS/depth/IIIIII.png (uint16, depth / kBopDepthScale rounded half to even
// as inout.save_depth) under `root`, and returns the frame's JSON entries.
BopFrame WriteBopFrame(const FrameView& view, const std::vector<TriangleMesh>& shapes,
                       const std::string& root, const BopLayout& layout = BopLayout());

// bop/test/0000SS/{scene_gt,scene_camera,scene_gt_info}.json of every scene in `frames` (in
// order: frames of a scene consecutive), bop/test_targets_bop19.json, and the models.
void WriteBopFiles(const std::vector<BopFrame>& frames, const std::vector<TriangleMesh>& shapes,
                   const std::string& root, const BopLayout& layout = BopLayout());

// models_info.json's entry of class `class_index` for a model whose PLY vertices are
// `vertices_mm`: diameter (max distance between vertices), min_x .. size_z, and the symmetries
// of the procedural shape that the simulated methods' flips use (synth/methods.cc).
nlohmann::ordered_json BopModelInfoJson(int class_index,
                                        const std::vector<Eigen::Vector3d>& vertices_mm);

}  // namespace posebench::synth
