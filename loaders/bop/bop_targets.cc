// test_targets_bop19.json (ReadBopTargets, loaders/bop/bop_dataset.h).
#include <algorithm>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/json_fields.h"
#include "core/json_input.h"
#include "loaders/bop/bop_dataset.h"

namespace posebench {

using nlohmann::json;

// bop_toolkit scripts/enumerate_test_targets.py: a JSON list of {scene_id, im_id, obj_id,
// inst_count}, one per (image, object).
std::map<FrameId, std::map<int, int>> ReadBopTargets(const std::string& path,
                                                     const std::vector<int>& scene_ids,
                                                     const ObjectClasses& classes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadBopTargets(in, path, scene_ids, classes);
}

std::map<FrameId, std::map<int, int>> ReadBopTargets(std::istream& in, const std::string& path,
                                                     const std::vector<int>& scene_ids,
                                                     const ObjectClasses& classes) {
  const json root = ReadJsonStrict(in, path);
  const JsonFieldReader r(path);
  if (!root.is_array() || root.empty()) {
    r.Expected("", "a non-empty JSON array of {scene_id, im_id, obj_id, inst_count}", root);
  }
  std::map<FrameId, std::map<int, int>> targets;
  for (size_t i = 0; i < root.size(); ++i) {
    const std::string item = JsonFieldReader::Index("", i);
    const json& t = root[i];
    if (!t.is_object()) r.Expected(item, "an object {scene_id, im_id, obj_id, inst_count}", t);
    auto integer = [&](const char* name, int min) {
      return static_cast<int>(r.Int(t, item, name, min, 1'000'000'000));
    };
    const FrameId id{integer("scene_id", 0), integer("im_id", 0)};
    const int obj_id = integer("obj_id", 1);
    const int count = integer("inst_count", 1);
    if (!classes.IsValidIndex(obj_id)) {
      r.Fail(item + ".obj_id", fmt::format("expected an obj_id in 1..{} (the objects of the models "
                                           "folder), got {}",
                                           classes.size(), obj_id));
    }
    if (!std::binary_search(scene_ids.begin(), scene_ids.end(), id.scene)) {
      r.Fail(item + ".scene_id", fmt::format("expected a scene of the split, got {} (no folder "
                                             "{:06d}/)",
                                             id.scene, id.scene));
    }
    if (!targets[id].emplace(obj_id, count).second) {
      r.Fail(item,
             fmt::format("expected each target once, got scene_id {} im_id {} obj_id {} twice",
                         id.scene, id.frame, obj_id));
    }
  }
  return targets;
}

}  // namespace posebench
