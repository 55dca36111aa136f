#include "loaders/bop/bop_dataset.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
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

// A top-level key that is an id ("48", "1"): a non-negative integer.
int IdKey(const std::string& key, const std::string& path, const char* what) {
  const auto value = ParseInt(key);
  if (!value || *value < 0 || *value > 1'000'000'000 || Trim(key).size() != key.size()) {
    throw InputError(path, Field(key),
                     fmt::format("expected a key that is an {} (integer >= 0)", what));
  }
  return static_cast<int>(*value);
}

std::vector<double> Numbers(const json& value, size_t count, const std::string& path,
                            const std::string& field) {
  bool ok = value.is_array() && value.size() == count;
  for (size_t i = 0; ok && i < count; ++i) ok = value[i].is_number();
  if (!ok) {
    throw InputError(path, Field(field),
                     fmt::format("expected {} numbers, got {}", count,
                                 value.is_array() ? fmt::format("an array of {}", value.size())
                                                  : std::string(TypeName(value))));
  }
  std::vector<double> numbers(count);
  for (size_t i = 0; i < count; ++i) numbers[i] = value[i].get<double>();
  return numbers;
}

double Number(const json& value, const std::string& path, const std::string& field) {
  if (!value.is_number()) {
    throw InputError(path, Field(field), fmt::format("expected a number, got {}", TypeName(value)));
  }
  return value.get<double>();
}

Eigen::Matrix3d RowMajor3(const std::vector<double>& v) {
  Eigen::Matrix3d m;
  m << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return m;
}

void CheckObjectOfIds(const json& root, const std::string& path) {
  if (!root.is_object()) {
    throw InputError(path, "",
                     fmt::format("expected a JSON object keyed by id, got {}", TypeName(root)));
  }
}

BopModelInfo ParseModelInfo(int obj_id, const json& value, const std::string& path,
                            const std::string& key, RotationMode rotations) {
  if (!value.is_object()) {
    throw InputError(path, Field(key), fmt::format("expected an object, got {}", TypeName(value)));
  }
  BopModelInfo info;
  info.obj_id = obj_id;
  const double diameter_mm = Number(Member(value, "diameter", path, key), path, key + ".diameter");
  if (!(diameter_mm > 0.0)) {
    throw InputError(path, Field(key + ".diameter"),
                     fmt::format("expected a diameter > 0 (mm), got {}", diameter_mm));
  }
  info.diameter = diameter_mm * kMetresPerMm;
  if (value.contains("min_x")) {
    Eigen::Vector3d box_min;
    Eigen::Vector3d box_size;
    const char* kMin[3] = {"min_x", "min_y", "min_z"};
    const char* kSize[3] = {"size_x", "size_y", "size_z"};
    for (int i = 0; i < 3; ++i) {
      box_min[i] = Number(Member(value, kMin[i], path, key), path, key + "." + kMin[i]);
      box_size[i] = Number(Member(value, kSize[i], path, key), path, key + "." + kSize[i]);
    }
    info.box_min = box_min * kMetresPerMm;
    info.box_size = box_size * kMetresPerMm;
  }
  if (const auto it = value.find("symmetries_discrete"); it != value.end()) {
    const std::string field = key + ".symmetries_discrete";
    if (!it->is_array()) {
      throw InputError(path, Field(field), fmt::format("expected an array, got {}", TypeName(*it)));
    }
    for (size_t s = 0; s < it->size(); ++s) {
      const std::string item = fmt::format("{}[{}]", field, s);
      const std::vector<double> m = Numbers((*it)[s], 16, path, item);
      Eigen::Matrix3d r;
      r << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
      const Eigen::Vector3d t(m[3], m[7], m[11]);
      const PoseOrDefect pose =
          Rigid3FromMatrix(r, t * kMetresPerMm, kRotationTolerance, rotations);
      if (!pose.ok() || m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0) {
        throw InputError(path, Field(item),
                         "expected a rigid 4x4 transform, row-major (rotation, translation in "
                         "mm, last row 0 0 0 1)");
      }
      info.symmetries_discrete.push_back(pose.pose);
    }
  }
  if (const auto it = value.find("symmetries_continuous"); it != value.end()) {
    const std::string field = key + ".symmetries_continuous";
    if (!it->is_array()) {
      throw InputError(path, Field(field), fmt::format("expected an array, got {}", TypeName(*it)));
    }
    for (size_t s = 0; s < it->size(); ++s) {
      const std::string item = fmt::format("{}[{}]", field, s);
      const json& sym = (*it)[s];
      if (!sym.is_object()) {
        throw InputError(path, Field(item),
                         fmt::format("expected an object {{axis, offset}}, got {}", TypeName(sym)));
      }
      const std::vector<double> axis =
          Numbers(Member(sym, "axis", path, item), 3, path, item + ".axis");
      const std::vector<double> offset =
          Numbers(Member(sym, "offset", path, item), 3, path, item + ".offset");
      BopContinuousSymmetry c;
      c.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
      if (!(c.axis.norm() > 1e-12)) {
        throw InputError(path, Field(item + ".axis"), "expected a non-zero axis");
      }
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
  CheckObjectOfIds(infos, source);
  std::map<int, BopModelInfo> out;
  for (const auto& [key, value] : infos.items()) {
    const int obj_id = IdKey(key, source, "obj_id");
    out[obj_id] = ParseModelInfo(obj_id, value, source, key, rotations);
  }
  return out;
}

std::map<int, std::vector<GtInstance>> ReadBopSceneGt(std::istream& in, const std::string& source,
                                                      const ObjectClasses& classes,
                                                      RotationMode rotations) {
  const std::string& gt_path = source;
  const json gt = ReadJsonStrict(in, gt_path);
  CheckObjectOfIds(gt, gt_path);
  std::map<int, std::vector<GtInstance>> out;
  for (const auto& [key, list] : gt.items()) {
    const int im_id = IdKey(key, gt_path, "im_id");
    if (!list.is_array()) {
      throw InputError(gt_path, Field(key),
                       fmt::format("expected an array of instances, got {}", TypeName(list)));
    }
    std::vector<GtInstance>& instances = out[im_id];
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string item = fmt::format("{}[{}]", key, k);
      const json& entry = list[k];
      if (!entry.is_object()) {
        throw InputError(gt_path, Field(item),
                         fmt::format("expected an object {{cam_R_m2c, cam_t_m2c, obj_id}}, got {}",
                                     TypeName(entry)));
      }
      const json& obj_id = Member(entry, "obj_id", gt_path, item);
      if (!obj_id.is_number_integer() || obj_id.get<long long>() < 0 ||
          obj_id.get<long long>() > 1'000'000'000 || !classes.IsValidIndex(obj_id.get<int>())) {
        throw InputError(gt_path, Field(item + ".obj_id"),
                         fmt::format("expected an obj_id in 1..{} (YCB-Video), got {}",
                                     classes.size(), obj_id.dump()));
      }
      const std::vector<double> r =
          Numbers(Member(entry, "cam_R_m2c", gt_path, item), 9, gt_path, item + ".cam_R_m2c");
      const std::vector<double> t =
          Numbers(Member(entry, "cam_t_m2c", gt_path, item), 3, gt_path, item + ".cam_t_m2c");
      const PoseOrDefect pose =
          Rigid3FromMatrix(RowMajor3(r), Eigen::Vector3d(t[0], t[1], t[2]) * kMetresPerMm,
                           kRotationTolerance, rotations);
      if (!pose.ok()) {
        throw InputError(gt_path, Field(item + ".cam_R_m2c"),
                         fmt::format("expected a rotation matrix (row-major, orthonormal within "
                                     "1e-3, det +1), got {}",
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
  const std::string& camera_path = source;
  const json cameras = ReadJsonStrict(in, camera_path);
  CheckObjectOfIds(cameras, camera_path);
  std::map<int, BopCamera> out;
  for (const auto& [key, value] : cameras.items()) {
    const int im_id = IdKey(key, camera_path, "im_id");
    if (!value.is_object()) {
      throw InputError(
          camera_path, Field(key),
          fmt::format("expected an object {{cam_K, depth_scale}}, got {}", TypeName(value)));
    }
    BopCamera camera;
    camera.intrinsics = Intrinsics::FromMatrix(RowMajor3(
        Numbers(Member(value, "cam_K", camera_path, key), 9, camera_path, key + ".cam_K")));
    if (!camera.intrinsics.IsValid()) {
      throw InputError(camera_path, Field(key + ".cam_K"),
                       "expected a pinhole matrix [fx 0 cx 0 fy cy 0 0 1] with fx, fy > 0");
    }
    if (const auto it = value.find("depth_scale"); it != value.end()) {
      camera.depth_scale = Number(*it, camera_path, key + ".depth_scale");
      if (!(camera.depth_scale > 0.0)) {
        throw InputError(camera_path, Field(key + ".depth_scale"),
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
  std::unique_ptr<BopDataset> dataset(new BopDataset());
  dataset->root_ = root;
  dataset->split_ = split;
  dataset->rotations_ = rotations;
  dataset->classes_ = ObjectClasses::Ycbv();
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root, "", "expected a BOP dataset folder");
  const fs::path split_dir = fs::path(root) / split;
  if (!fs::is_directory(split_dir, ec)) {
    throw InputError(split_dir.string(), "",
                     fmt::format("expected the split folder '{}' of a BOP dataset", split));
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
  const std::string targets_path = (fs::path(root) / "test_targets_bop19.json").string();
  if (split == "test" && fs::is_regular_file(targets_path, ec)) {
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
    CheckObjectOfIds(infos, info_path);
    for (const auto& [key, list] : infos.items()) {
      const int im_id = IdKey(key, info_path, "im_id");
      const auto it = scene->gt.find(im_id);
      if (it == scene->gt.end()) continue;  // info without ground truth: nothing to annotate
      if (!list.is_array() || list.size() != it->second.size()) {
        throw InputError(info_path, Field(key),
                         fmt::format("expected an array of {} entries (one per instance of "
                                     "scene_gt.json)",
                                     it->second.size()));
      }
      for (size_t k = 0; k < list.size(); ++k) {
        const std::string item = fmt::format("{}[{}]", key, k);
        if (!list[k].is_object()) {
          throw InputError(info_path, Field(item), "expected an object {visib_fract, ...}");
        }
        if (const auto v = list[k].find("visib_fract"); v != list[k].end()) {
          it->second[k].visible_fraction = Number(*v, info_path, item + ".visib_fract");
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

FrameGt BopDataset::LoadFrameGt(const FrameId& id) const {
  const std::shared_ptr<const Scene> scene = GetScene(id.scene);
  if (scene == nullptr) {
    throw InputError(SceneDir(id.scene), "",
                     fmt::format("expected the scene folder of frame {} (scene_id {})",
                                 id.ToString(), id.scene));
  }
  const auto gt = scene->gt.find(id.frame);
  if (gt == scene->gt.end()) {
    throw InputError(scene->gt_path, Field(std::to_string(id.frame)),
                     fmt::format("expected the ground truth of im_id {}", id.frame));
  }
  const auto camera = scene->cameras.find(id.frame);
  if (camera == scene->cameras.end()) {
    throw InputError(scene->camera_path, Field(std::to_string(id.frame)),
                     fmt::format("expected the camera (cam_K) of im_id {}", id.frame));
  }
  FrameGt frame;
  frame.id = id;
  frame.intrinsics = camera->second.intrinsics;
  const auto targets = targets_.find(id);
  if (targets == targets_.end()) {
    frame.instances = gt->second;
    return frame;
  }
  // bop_toolkit eval_calc_scores.py (visib_gt_min < 0): the inst_count most visible instances
  // of each target object are valid; Python's stable sort keeps file order among ties.
  const std::vector<GtInstance>& all = gt->second;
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
    throw InputError(scene->camera_path, Field(std::to_string(id.frame)),
                     fmt::format("expected the camera of im_id {}", id.frame));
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
