// The BOP layout of any BOP dataset (bop.felk.cvut.cz, bop_toolkit docs/bop_datasets_format.md;
// lm, lmo, tless, tudl, icbin, itodd, hb, ycbv, ...: loaders/bop/bop_dataset_params.h):
//   ROOT/<split>/0000SS/scene_gt.json       per im_id: [{cam_R_m2c (9, row-major), cam_t_m2c
//                                             (3, mm), obj_id}]
//   ROOT/<split>/0000SS/scene_camera.json   per im_id: {cam_K (9, row-major), depth_scale}
//   ROOT/<split>/0000SS/scene_gt_info.json  optional: per im_id [{visib_fract, ...}]
//   ROOT/models_eval/obj_0000XX.ply         model points (vertices), mm; ROOT/models/ when
//                                             models_eval/ is absent
//   ROOT/models_eval/models_info.json       optional: per obj_id {diameter (mm), min_x..size_z,
//                                             symmetries_discrete, symmetries_continuous}
//   ROOT/test_targets_bop19.json            optional (test splits only: "test", "test_<type>"):
//                                             [{scene_id, im_id, obj_id, inst_count}], the BOP19
//                                             evaluation targets
// <split> is the dataset's test split folder (dataset_params.py: "test", tless and hb
// "test_primesense") unless given. Millimetres become metres here, once, at load. The classes
// are the obj_ids 1..N, N the largest obj_id of the models folder (obj_NNNNNN.ply) and its
// models_info.json; class k is obj_id k, named as YCB-Video's class k for ycbv and
// "obj_NNNNNN" for the other datasets. A frame is FrameId{scene_id, im_id}.
// docs/formats-bop.md.
//
// Thread safety: const methods may be called from several threads at once (each scene's JSON
// is parsed once, on first use, and cached under a mutex).
#pragma once

#include <istream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"
#include "loaders/bop/bop_dataset_params.h"
#include "loaders/dataset/dataset.h"

namespace posebench {

// A continuous symmetry (bop_toolkit misc.get_symmetry_transformations): rotation about `axis`
// through `offset` (metres), any angle.
struct BopContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

// One entry of models_info.json, in metres.
struct BopModelInfo {
  int obj_id = 0;
  double diameter = 0.0;  // metres (the file's "diameter" is in mm)
  // Bounding box: min corner and size (metres), when the file gives min_x.. / size_x..
  std::optional<Eigen::Vector3d> box_min;
  std::optional<Eigen::Vector3d> box_size;
  // model_from_model transforms that leave the object looking the same (the file's 4x4
  // row-major matrices, translation mm -> metres). The identity is not included.
  std::vector<Rigid3> symmetries_discrete;
  std::vector<BopContinuousSymmetry> symmetries_continuous;
  bool IsSymmetric() const {
    return !symmetries_discrete.empty() || !symmetries_continuous.empty();
  }
};

// test_targets_bop19.json (bop_toolkit scripts/enumerate_test_targets.py): a JSON array of
// {scene_id, im_id, obj_id, inst_count}, one per (image, object). Returns inst_count by obj_id
// per frame. InputError naming the file and the entry ("field '[3].obj_id'") for anything else,
// a scene not in `scene_ids`, an obj_id outside `classes` or a (frame, object) listed twice.
std::map<FrameId, std::map<int, int>> ReadBopTargets(const std::string& path,
                                                     const std::vector<int>& scene_ids,
                                                     const ObjectClasses& classes);
std::map<FrameId, std::map<int, int>> ReadBopTargets(std::istream& in, const std::string& source,
                                                     const std::vector<int>& scene_ids,
                                                     const ObjectClasses& classes);

// The per-file readers BopDataset uses (stream overloads: messages name `source`). Each throws
// InputError naming the file and the field ("field '3[0].cam_R_m2c'") for anything malformed.
// scene_gt.json: instances per im_id, in file order; obj_id must be a class of `classes`.
std::map<int, std::vector<GtInstance>> ReadBopSceneGt(std::istream& in, const std::string& source,
                                                      const ObjectClasses& classes,
                                                      RotationMode rotations);
// scene_camera.json: the camera per im_id.
struct BopCamera {
  Intrinsics intrinsics;
  double depth_scale = 1.0;
};
std::map<int, BopCamera> ReadBopSceneCamera(std::istream& in, const std::string& source);
// models_info.json: per obj_id.
std::map<int, BopModelInfo> ReadBopModelsInfo(std::istream& in, const std::string& source,
                                              RotationMode rotations);

struct BopOpenOptions {
  // dataset_params.py's name of the dataset (FindBopDatasetParams); empty: the root folder's
  // name (BopDatasetFolderName), whose parameters are known or not (params()).
  std::string dataset;
  // The split folder; empty: the known dataset's test split (BopDatasetParams::SplitFolder),
  // else "test".
  std::string split;
  // Applies to scene_gt.json's cam_R_m2c and models_info's symmetries_discrete.
  RotationMode rotations = RotationMode::kAsStored;
};

class BopDataset : public Dataset {
 public:
  // Throws InputError when ROOT/<split> has no scene folder, when neither models_eval/ nor
  // models/ exists, when neither holds an obj_NNNNNN.ply nor a models_info.json entry, or when
  // models_info.json is present but malformed; UsageError when options.dataset is not a name
  // FindBopDatasetParams knows. Scene JSON files are read on first use.
  static std::unique_ptr<BopDataset> Open(const std::string& root, const BopOpenOptions& options);
  static std::unique_ptr<BopDataset> Open(const std::string& root, const std::string& split = "",
                                          RotationMode rotations = RotationMode::kAsStored);
  ~BopDataset() override;

  const std::string& root() const override { return root_; }
  const char* layout() const override { return "bop"; }
  const ObjectClasses& classes() const override { return classes_; }
  // The frames of test_targets_bop19.json when it is present, else every im_id of every scene's
  // scene_gt.json; in (scene, frame) order.
  std::vector<FrameId> DefaultFrames() const override;
  std::vector<FrameId> KeyframeList() const override { return {}; }
  std::string AnnotationPath(const FrameId& id) const override;  // .../0000SS/scene_gt.json
  bool HasFrame(const FrameId& id) const override;
  std::vector<int> FrameNumbers(int scene) const override;  // the im_ids of scene_gt.json
  // For a frame of test_targets_bop19.json, only the target instances, as bop_toolkit's
  // eval_calc_scores.py with visib_gt_min = -1 (BOP19): per target object the inst_count most
  // visible ground-truth instances (visib_fract, scene_gt_info.json; ties and unknown
  // visibility keep file order), in file order; other instances are left out, not misses.
  FrameGt LoadFrameGt(const FrameId& id) const override;
  // Every instance of scene_gt.json for the frame, in file order (index = bop_toolkit's gt_id),
  // with visib_fract from scene_gt_info.json (negative when the file or the entry has none).
  // Throws like LoadFrameGt.
  FrameGt LoadAllFrameGt(const FrameId& id) const;
  // Vertices of obj_0000XX.ply exactly as in the file (no merging), mm -> metres.
  std::vector<Eigen::Vector3d> LoadModelPoints(int class_index) const override;
  std::string ModelPath(int class_index) const override;
  // The obj_ids of models_info.json with symmetries; nullopt when the file is absent.
  std::optional<std::vector<int>> SymmetricClasses() const override;
  // ROOT/test_targets_bop19.json when it was read, else empty.
  const std::string& targets_path() const { return targets_path_; }
  // Per frame of the targets file, inst_count by obj_id; empty when there is no targets file.
  const std::map<FrameId, std::map<int, int>>& targets() const { return targets_; }

  const std::string& split() const { return split_; }  // the split folder ("test_primesense")
  // BopOpenOptions::dataset, else the root folder's name ("tless", or "bop" for a folder of
  // another name).
  const std::string& dataset_name() const { return dataset_name_; }
  // dataset_params.py's parameters of dataset_name(); nullopt when it is not a name bop_toolkit
  // knows (then the BOP19 evaluation needs --bop-image-width and --bop-vsd-delta, or the
  // dataset's name through --bop-dataset).
  const std::optional<BopDatasetParams>& params() const { return params_; }
  // The obj_ids with a model file (models_dir()/obj_NNNNNN.ply) or a models_info.json entry,
  // ascending.
  const std::vector<int>& obj_ids() const { return obj_ids_; }
  const std::string& models_dir() const { return models_dir_; }  // ROOT/models_eval or ROOT/models
  // The scene ids found under ROOT/<split> (folders named by digits only), ascending.
  const std::vector<int>& scene_ids() const { return scene_ids_; }
  // models_info.json of models_dir(), by obj_id; empty when the file is absent.
  const std::map<int, BopModelInfo>& model_infos() const { return model_infos_; }
  // nullptr when models_info.json is absent or does not list the object.
  const BopModelInfo* ModelInfo(int class_index) const;
  // depth_scale of the frame's scene_camera.json entry (depth image unit in mm; 1.0 when the
  // entry has none). Throws like LoadFrameGt.
  double DepthScale(const FrameId& id) const;

 private:
  struct Scene;
  BopDataset() = default;
  std::shared_ptr<const Scene> GetScene(int scene_id) const;  // nullptr: no such scene
  std::string SceneDir(int scene_id) const;

  std::string root_;
  std::string split_;
  std::string dataset_name_;
  std::optional<BopDatasetParams> params_;
  std::vector<int> obj_ids_;
  std::string models_dir_;
  RotationMode rotations_ = RotationMode::kAsStored;
  ObjectClasses classes_;
  std::vector<int> scene_ids_;
  std::map<int, BopModelInfo> model_infos_;
  bool has_model_infos_ = false;
  std::string targets_path_;
  std::map<FrameId, std::map<int, int>> targets_;
  mutable std::mutex mutex_;
  mutable std::map<int, std::shared_ptr<const Scene>> scenes_;
};

// Throws InputError when ROOT does not look like the layout (naming what is missing);
// `rotations` as for OpenYcbvDataset (loaders/ycbv/ycbv_dataset.h).
std::unique_ptr<Dataset> OpenBopDataset(const std::string& root, const std::string& split = "",
                                        RotationMode rotations = RotationMode::kAsStored);

}  // namespace posebench
