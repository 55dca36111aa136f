#include "loaders/bop/bop_dataset.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_fields.h"
#include "core/json_input.h"
#include "core/text.h"
#include "loaders/bop/bop_json.h"
#include "loaders/models/mesh.h"
#include "loaders/models/point_set.h"

namespace posebench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kMetresPerMm = 0.001;

using Reader = JsonFieldReader;

// A top-level key that is an id ("48", "1"): a non-negative integer.
int IdKey(const Reader& r, const std::string& key, const char* what) {
  const auto value = ParseInt(key);
  if (!value || *value < 0 || *value > 1'000'000'000 || Trim(key).size() != key.size()) {
    r.Fail(key, fmt::format("expected a key that is an {} (integer >= 0)", what));
  }
  return static_cast<int>(*value);
}

Eigen::Matrix3d RowMajor3(const std::vector<double>& v) {
  Eigen::Matrix3d m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}

void CheckObjectOfIds(const Reader& r, const json& root) {
  if (!root.is_object()) r.Expected("", "a JSON object keyed by id", root);
}

BopModelInfo ParseModelInfo(const Reader& r, int obj_id, const json& value, const std::string& key,
                            RotationMode rotations) {
  r.AsObject(value, key);
  BopModelInfo info;
  info.obj_id = obj_id;
  const double diameter_mm = r.Number(value, key, "diameter");
  if (!(diameter_mm > 0.0)) {
    r.Fail(key + ".diameter", fmt::format("expected a diameter > 0 (mm), got {}", diameter_mm));
  }
  info.diameter = diameter_mm * kMetresPerMm;
  if (Reader::Has(value, "min_x")) {
    Eigen::Vector3d box_min;
    Eigen::Vector3d box_size;
    const char* kMin[3] = {"min_x", "min_y", "min_z"};
    const char* kSize[3] = {"size_x", "size_y", "size_z"};
    for (int i = 0; i < 3; ++i) {
      box_min[i] = r.Number(value, key, kMin[i]);
      box_size[i] = r.Number(value, key, kSize[i]);
    }
    info.box_min = box_min * kMetresPerMm;
    info.box_size = box_size * kMetresPerMm;
  }
  if (Reader::Has(value, "symmetries_discrete")) {
    const std::string field = key + ".symmetries_discrete";
    const json& list = r.Array(value, key, "symmetries_discrete");
    for (size_t s = 0; s < list.size(); ++s) {
      const std::string item = Reader::Index(field, s);
      const std::vector<double> m = r.AsNumbers(list[s], item, 16);
      Eigen::Matrix3d rotation;
      rotation << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
      const Eigen::Vector3d t(m[3], m[7], m[11]);
      const PoseOrDefect pose =
          Rigid3FromMatrix(rotation, t * kMetresPerMm, kRotationTolerance, rotations);
      if (!pose.ok() || m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0) {
        r.Fail(item,
               "expected a rigid 4x4 transform, row-major (rotation, translation in mm, last row "
               "0 0 0 1)");
      }
      info.symmetries_discrete.push_back(pose.pose);
    }
  }
  if (Reader::Has(value, "symmetries_continuous")) {
    const std::string field = key + ".symmetries_continuous";
    const json& list = r.Array(value, key, "symmetries_continuous");
    for (size_t s = 0; s < list.size(); ++s) {
      const std::string item = Reader::Index(field, s);
      const json& sym = list[s];
      if (!sym.is_object()) r.Expected(item, "an object {axis, offset}", sym);
      const std::vector<double> axis = r.Numbers(sym, item, "axis", 3);
      const std::vector<double> offset = r.Numbers(sym, item, "offset", 3);
      BopContinuousSymmetry c;
      c.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
      if (!(c.axis.norm() > 1e-12)) r.Fail(item + ".axis", "expected a non-zero axis");
      c.axis.normalize();
      c.offset = Eigen::Vector3d(offset[0], offset[1], offset[2]) * kMetresPerMm;
      info.symmetries_continuous.push_back(c);
    }
  }
  return info;
}

}  // namespace

std::map<int, BopModelInfo> ReadBopModelsInfo(std::istream& in, const std::string& source,
                                              RotationMode rotations) {
  const json infos = ReadJsonStrict(in, source);
  const Reader r(source);
  CheckObjectOfIds(r, infos);
  std::map<int, BopModelInfo> out;
  for (const auto& [key, value] : infos.items()) {
    const int obj_id = IdKey(r, key, "obj_id");
    out[obj_id] = ParseModelInfo(r, obj_id, value, key, rotations);
  }
  return out;
}

std::map<int, std::vector<GtInstance>> ReadBopSceneGt(std::istream& in, const std::string& source,
                                                      const ObjectClasses& classes,
                                                      RotationMode rotations) {
  const json gt = ReadJsonStrict(in, source);
  const Reader r(source);
  CheckObjectOfIds(r, gt);
  std::map<int, std::vector<GtInstance>> out;
  for (const auto& [key, list] : gt.items()) {
    const int im_id = IdKey(r, key, "im_id");
    if (!list.is_array()) r.Expected(key, "an array of instances", list);
    std::vector<GtInstance>& instances = out[im_id];
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string item = Reader::Index(key, k);
      const json& entry = list[k];
      if (!entry.is_object()) r.Expected(item, "an object {cam_R_m2c, cam_t_m2c, obj_id}", entry);
      const json& obj_id = r.Field(entry, item, "obj_id");
      if (!obj_id.is_number_integer() || obj_id.get<long long>() < 0 ||
          obj_id.get<long long>() > 1'000'000'000 || !classes.IsValidIndex(obj_id.get<int>())) {
        r.Expected(
            item + ".obj_id",
            fmt::format("an obj_id in 1..{} (the objects of the models folder)", classes.size()),
            obj_id);
      }
      const std::vector<double> rotation = r.Numbers(entry, item, "cam_R_m2c", 9);
      const std::vector<double> t = r.Numbers(entry, item, "cam_t_m2c", 3);
      const PoseOrDefect pose =
          Rigid3FromMatrix(RowMajor3(rotation), Eigen::Vector3d(t[0], t[1], t[2]) * kMetresPerMm,
                           kRotationTolerance, rotations);
      if (!pose.ok()) {
        r.Fail(item + ".cam_R_m2c",
               fmt::format("expected a rotation matrix (row-major, orthonormal within 1e-3, det "
                           "+1), got {}",
                           PoseDefectName(pose.defect)));
      }
      GtInstance instance;
      instance.class_index = obj_id.get<int>();
      instance.cam_from_model = pose.pose;
      instances.push_back(instance);
    }
  }
  return out;
}

std::map<int, BopCamera> ReadBopSceneCamera(std::istream& in, const std::string& source) {
  const json cameras = ReadJsonStrict(in, source);
  const Reader r(source);
  CheckObjectOfIds(r, cameras);
  std::map<int, BopCamera> out;
  for (const auto& [key, value] : cameras.items()) {
    const int im_id = IdKey(r, key, "im_id");
    if (!value.is_object()) r.Expected(key, "an object {cam_K, depth_scale}", value);
    BopCamera camera;
    camera.intrinsics = Intrinsics::FromMatrix(RowMajor3(r.Numbers(value, key, "cam_K", 9)));
    if (!camera.intrinsics.IsValid()) {
      r.Fail(key + ".cam_K", "expected a pinhole matrix [fx 0 cx 0 fy cy 0 0 1] with fx, fy > 0");
    }
    if (Reader::Has(value, "depth_scale")) {
      camera.depth_scale = r.Number(value, key, "depth_scale");
      if (!(camera.depth_scale > 0.0)) {
        r.Fail(key + ".depth_scale",
               fmt::format("expected a depth_scale > 0 (mm per depth unit), got {}",
                           camera.depth_scale));
      }
    }
    out[im_id] = camera;
  }
  return out;
}

struct BopDataset::Scene {
  std::string gt_path;
  std::string camera_path;
  std::map<int, std::vector<GtInstance>> gt;
  std::map<int, BopCamera> cameras;
};

BopDataset::~BopDataset() = default;

std::unique_ptr<BopDataset> BopDataset::Open(const std::string& root, const std::string& split,
                                             RotationMode rotations) {
  BopOpenOptions options;
  options.split = split;
  options.rotations = rotations;
  return Open(root, options);
}

std::unique_ptr<BopDataset> BopDataset::Open(const std::string& root,
                                             const BopOpenOptions& options) {
  std::unique_ptr<BopDataset> dataset(new BopDataset());
  dataset->root_ = root;
  dataset->rotations_ = options.rotations;
  const RotationMode rotations = options.rotations;
  if (!options.dataset.empty()) {
    dataset->params_ = FindBopDatasetParams(options.dataset);
    if (!dataset->params_) {
      throw UsageError("--bop-dataset: " +
                       UnknownChoiceMessage("BOP dataset", options.dataset, KnownBopDatasets()));
    }
    dataset->dataset_name_ = options.dataset;
  } else {
    dataset->dataset_name_ = BopDatasetFolderName(root);
    dataset->params_ = FindBopDatasetParams(dataset->dataset_name_);
  }
  std::string split = options.split;
  if (split.empty()) split = dataset->params_ ? dataset->params_->SplitFolder() : "test";
  dataset->split_ = split;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root, "", "expected a BOP dataset folder");
  const fs::path split_dir = fs::path(root) / split;
  if (!fs::is_directory(split_dir, ec)) {
    throw InputError(split_dir.string(), "",
                     dataset->params_ && options.split.empty()
                         ? fmt::format("expected the test split folder '{}' of the BOP dataset {} "
                                       "(bop_toolkit's dataset_params.py)",
                                       split, dataset->dataset_name_)
                         : fmt::format("expected the split folder '{}' of a BOP dataset", split));
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(split_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.empty() ||
        !std::all_of(name.begin(), name.end(), [](char c) { return std::isdigit(c) != 0; })) {
      continue;
    }
    const auto id = ParseInt(name);
    if (!id || *id > 1'000'000'000) continue;
    if (!fs::is_regular_file(entry.path() / "scene_gt.json", ec)) {
      throw InputError((entry.path() / "scene_gt.json").string(), "",
                       "expected the scene's ground truth (every scene folder of a BOP split "
                       "has one)");
    }
    dataset->scene_ids_.push_back(static_cast<int>(*id));
  }
  if (ec) throw InputError(split_dir.string(), "", "cannot list folder: " + ec.message());
  std::sort(dataset->scene_ids_.begin(), dataset->scene_ids_.end());
  if (dataset->scene_ids_.empty()) {
    throw InputError(split_dir.string(), "",
                     "expected scene folders (0000SS/scene_gt.json), found none");
  }
  // eval_calc_errors.py reads the models of get_model_params(..., model_type="eval"):
  // models_eval/ (posebench falls back to models/ when a dataset has no models_eval/).
  if (fs::is_directory(fs::path(root) / "models_eval", ec)) {
    dataset->models_dir_ = (fs::path(root) / "models_eval").string();
  } else if (fs::is_directory(fs::path(root) / "models", ec)) {
    dataset->models_dir_ = (fs::path(root) / "models").string();
  } else {
    throw InputError(root, "", "expected a models_eval/ or models/ folder (obj_0000XX.ply)");
  }
  const std::string info_path = (fs::path(dataset->models_dir_) / "models_info.json").string();
  if (fs::is_regular_file(info_path, ec)) {
    dataset->has_model_infos_ = true;
    std::ifstream in(info_path, std::ios::binary);
    if (!in) throw InputError(info_path, "", "cannot open file");
    dataset->model_infos_ = ReadBopModelsInfo(in, info_path, rotations);
  }
  // The objects: every obj_NNNNNN.ply of the models folder and every models_info.json entry.
  std::set<int> obj_ids;
  for (const auto& [obj_id, info] : dataset->model_infos_) obj_ids.insert(obj_id);
  for (const int obj_id : BopModelFileObjIds(dataset->models_dir_)) obj_ids.insert(obj_id);
  obj_ids.erase(0);  // obj_id 0 is no class (class indices are 1-based)
  if (obj_ids.empty()) {
    throw InputError(dataset->models_dir_, "",
                     "expected object models (obj_NNNNNN.ply) or a models_info.json with "
                     "entries, found neither");
  }
  dataset->obj_ids_.assign(obj_ids.begin(), obj_ids.end());
  dataset->classes_ = BopObjectClasses(dataset->dataset_name_, *obj_ids.rbegin());
  const std::string targets_path = (fs::path(root) / kBopTargetsFilename).string();
  const bool test_split = split == "test" || split.rfind("test_", 0) == 0;
  if (test_split && fs::is_regular_file(targets_path, ec)) {
    dataset->targets_path_ = targets_path;
    dataset->targets_ = ReadBopTargets(targets_path, dataset->scene_ids_, dataset->classes_);
  }
  return dataset;
}

std::string BopDataset::SceneDir(int scene_id) const {
  return fmt::format("{}/{}/{:06d}", root_, split_, scene_id);
}

std::shared_ptr<const BopDataset::Scene> BopDataset::GetScene(int scene_id) const {
  if (!std::binary_search(scene_ids_.begin(), scene_ids_.end(), scene_id)) return nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = scenes_.find(scene_id);
    if (it != scenes_.end()) return it->second;
  }
  // Parsed outside the lock so that threads asking for other scenes do not wait; when two
  // threads parse the same scene, the first to finish wins and both see the same data.
  auto scene = std::make_shared<Scene>();
  const std::string dir = SceneDir(scene_id);
  scene->gt_path = dir + "/scene_gt.json";
  scene->camera_path = dir + "/scene_camera.json";
  {
    std::ifstream in(scene->gt_path, std::ios::binary);
    if (!in) throw InputError(scene->gt_path, "", "cannot open file");
    scene->gt = ReadBopSceneGt(in, scene->gt_path, classes_, rotations_);
  }
  {
    std::ifstream in(scene->camera_path, std::ios::binary);
    if (!in) throw InputError(scene->camera_path, "", "cannot open file");
    scene->cameras = ReadBopSceneCamera(in, scene->camera_path);
  }
  const std::string info_path = dir + "/scene_gt_info.json";
  std::error_code ec;
  if (fs::is_regular_file(info_path, ec)) {
    const json infos = ReadJsonFile(info_path);
    const Reader r(info_path);
    CheckObjectOfIds(r, infos);
    for (const auto& [key, list] : infos.items()) {
      const int im_id = IdKey(r, key, "im_id");
      const auto it = scene->gt.find(im_id);
      if (it == scene->gt.end()) continue;  // info without ground truth: nothing to annotate
      if (!list.is_array() || list.size() != it->second.size()) {
        r.Expected(key,
                   fmt::format("an array of {} entries (one per instance of scene_gt.json)",
                               it->second.size()),
                   list);
      }
      for (size_t k = 0; k < list.size(); ++k) {
        const std::string item = Reader::Index(key, k);
        if (!list[k].is_object()) r.Expected(item, "an object {visib_fract, ...}", list[k]);
        if (Reader::Has(list[k], "visib_fract")) {
          it->second[k].visible_fraction = r.Number(list[k], item, "visib_fract");
        }
      }
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  return scenes_.emplace(scene_id, std::move(scene)).first->second;
}

std::vector<FrameId> BopDataset::DefaultFrames() const {
  std::vector<FrameId> frames;
  if (!targets_path_.empty()) {
    for (const auto& [id, objects] : targets_) frames.push_back(id);
    return frames;
  }
  for (const int scene_id : scene_ids_) {
    for (const auto& [im_id, instances] : GetScene(scene_id)->gt) {
      frames.push_back(FrameId{scene_id, im_id});
    }
  }
  return frames;
}

std::string BopDataset::AnnotationPath(const FrameId& id) const {
  return SceneDir(id.scene) + "/scene_gt.json";
}

bool BopDataset::HasFrame(const FrameId& id) const {
  const std::shared_ptr<const Scene> scene = GetScene(id.scene);
  return scene != nullptr && scene->gt.count(id.frame) > 0;
}

std::vector<int> BopDataset::FrameNumbers(int scene_id) const {
  std::vector<int> numbers;
  const std::shared_ptr<const Scene> scene = GetScene(scene_id);
  if (scene == nullptr) return numbers;
  for (const auto& [frame, instances] : scene->gt) numbers.push_back(frame);
  return numbers;  // std::map: ascending
}

FrameGt BopDataset::LoadFrameGt(const FrameId& id) const {
  FrameGt frame = LoadAllFrameGt(id);
  const auto targets = targets_.find(id);
  if (targets == targets_.end()) return frame;
  // bop_toolkit eval_calc_scores.py (visib_gt_min < 0): the inst_count most visible instances
  // of each target object are valid; Python's stable sort keeps file order among ties.
  const std::vector<GtInstance> all = std::move(frame.instances);
  frame.instances.clear();
  std::vector<size_t> order(all.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return all[a].visible_fraction > all[b].visible_fraction;
  });
  std::map<int, int> to_add = targets->second;
  std::vector<bool> valid(all.size(), false);
  for (const size_t k : order) {
    const auto it = to_add.find(all[k].class_index);
    if (it != to_add.end() && it->second > 0) {
      valid[k] = true;
      --it->second;
    }
  }
  for (size_t k = 0; k < all.size(); ++k) {
    if (valid[k]) frame.instances.push_back(all[k]);
  }
  return frame;
}

FrameGt BopDataset::LoadAllFrameGt(const FrameId& id) const {
  const std::shared_ptr<const Scene> scene = GetScene(id.scene);
  if (scene == nullptr) {
    throw InputError(SceneDir(id.scene), "",
                     fmt::format("expected the scene folder of frame {} (scene_id {})",
                                 id.ToString(), id.scene));
  }
  const auto gt = scene->gt.find(id.frame);
  if (gt == scene->gt.end()) {
    Reader(scene->gt_path)
        .Fail(std::to_string(id.frame),
              fmt::format("expected the ground truth of im_id {}", id.frame));
  }
  const auto camera = scene->cameras.find(id.frame);
  if (camera == scene->cameras.end()) {
    Reader(scene->camera_path)
        .Fail(std::to_string(id.frame),
              fmt::format("expected the camera (cam_K) of im_id {}", id.frame));
  }
  FrameGt frame;
  frame.id = id;
  frame.intrinsics = camera->second.intrinsics;
  frame.instances = gt->second;
  return frame;
}

std::optional<std::vector<int>> BopDataset::SymmetricClasses() const {
  if (!has_model_infos_) return std::nullopt;
  std::vector<int> classes;
  for (const auto& [obj_id, info] : model_infos_) {
    if (info.IsSymmetric()) classes.push_back(obj_id);
  }
  return classes;
}

double BopDataset::DepthScale(const FrameId& id) const {
  const std::shared_ptr<const Scene> scene = GetScene(id.scene);
  if (scene == nullptr) {
    throw InputError(SceneDir(id.scene), "", "expected the scene folder");
  }
  const auto camera = scene->cameras.find(id.frame);
  if (camera == scene->cameras.end()) {
    Reader(scene->camera_path)
        .Fail(std::to_string(id.frame), fmt::format("expected the camera of im_id {}", id.frame));
  }
  return camera->second.depth_scale;
}

std::string BopDataset::ModelPath(int class_index) const {
  return fmt::format("{}/obj_{:06d}.ply", models_dir_, class_index);
}

std::vector<Eigen::Vector3d> BopDataset::LoadModelPoints(int class_index) const {
  POSEBENCH_CHECK_MSG(classes_.IsValidIndex(class_index),
                      fmt::format("class index {} out of range", class_index));
  MeshLoadOptions options;
  options.scale = kMetresPerMm;
  options.join_identical_vertices = false;
  std::vector<Eigen::Vector3d> points = LoadMesh(ModelPath(class_index), options).vertices;
  RequireModelPoints(points, ModelPath(class_index));
  return points;
}

const BopModelInfo* BopDataset::ModelInfo(int class_index) const {
  const auto it = model_infos_.find(class_index);
  return it == model_infos_.end() ? nullptr : &it->second;
}

std::unique_ptr<Dataset> OpenBopDataset(const std::string& root, const std::string& split,
                                        RotationMode rotations) {
  return BopDataset::Open(root, split, rotations);
}

}  // namespace posebench
