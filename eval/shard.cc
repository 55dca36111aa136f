#include "eval/shard.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_fields.h"
#include "core/json_input.h"
#include "core/json_output.h"
#include "core/text.h"
#include "eval/results.h"
#include "eval/sha256.h"
#include "loaders/dataset/dataset.h"

namespace posebench {
namespace {

using nlohmann::json;

// The first differing path of two JSON values, with both values; empty when equal.
std::string FirstDifference(const json& a, const json& b, const std::string& path,
                            std::string* a_text, std::string* b_text) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const std::string& k : keys) {
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) {
        *a_text = a.contains(k) ? a[k].dump() : "absent";
        *b_text = b.contains(k) ? b[k].dump() : "absent";
        return sub;
      }
      const std::string d = FirstDifference(a[k], b[k], sub, a_text, b_text);
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string d =
          FirstDifference(a[i], b[i], fmt::format("{}[{}]", path, i), a_text, b_text);
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a == b) return "";
  *a_text = a.dump();
  *b_text = b.dump();
  return path;
}

// `text` with each occurrence of `root` that is a whole path prefix (after the start, ':' or '=',
// before the end, '/' or ':') written "$DATASET".
std::string WithDatasetPrefix(const std::string& text, const std::string& root) {
  if (root.empty()) return text;
  std::string out;
  size_t from = 0;
  for (size_t at = text.find(root); at != std::string::npos; at = text.find(root, at + 1)) {
    const size_t end = at + root.size();
    const bool starts = at == 0 || text[at - 1] == ':' || text[at - 1] == '=';
    const bool ends = end == text.size() || text[end] == '/' || text[end] == ':';
    if (!starts || !ends || at < from) continue;
    out += text.substr(from, at - from) + "$DATASET";
    from = end;
  }
  return out + text.substr(from);
}

void RelativizePaths(json& value, const std::vector<std::string>& roots) {
  if (value.is_string()) {
    std::string text = value.get<std::string>();
    for (const std::string& root : roots) text = WithDatasetPrefix(text, root);
    value = text;
  } else if (value.is_object() || value.is_array()) {
    for (auto& item : value) RelativizePaths(item, roots);
  }
}

// The root as given and its absolute, normal form, without trailing '/', longest first.
std::vector<std::string> RootForms(const std::string& root) {
  namespace fs = std::filesystem;
  auto trimmed = [](std::string text) {
    while (text.size() > 1 && text.back() == '/') text.pop_back();
    return text;
  };
  std::vector<std::string> forms = {trimmed(fs::absolute(root).lexically_normal().string()),
                                    trimmed(root)};
  if (forms[1] == forms[0] || forms[1].empty()) forms.pop_back();
  return forms;
}

}  // namespace

DatasetIdentity IdentifyDataset(const Dataset& dataset) {
  DatasetIdentity identity;
  identity.root = dataset.root();
  for (int k = 1; k <= dataset.classes().size(); ++k) {
    const std::string path = dataset.ModelPath(k);
    std::error_code ec;
    identity.model_sha256[dataset.classes().Name(k)] =
        std::filesystem::is_regular_file(path, ec) ? Sha256HexOfFile(path) : "absent";
  }
  return identity;
}

ShardSpec ParseShardSpec(const std::string& text) {
  const std::string rule = fmt::format(
      "--shard '{}': expected i/n with whole numbers 1 <= i <= n (the i-th of n shards, "
      "counted from 1)",
      text);
  const std::vector<std::string_view> parts = Split(text, '/');
  if (parts.size() != 2) throw UsageError(rule);
  const std::optional<long long> i = ParseInt(Trim(parts[0]));
  const std::optional<long long> n = ParseInt(Trim(parts[1]));
  if (!i || !n || *n < 1 || *n > 1000000 || *i < 1 || *i > *n) throw UsageError(rule);
  return ShardSpec{static_cast<int>(*i), static_cast<int>(*n)};
}

std::map<int, int> AssignSequences(const std::vector<FrameId>& frames, int count) {
  std::map<int, int64_t> sizes;
  for (const FrameId& id : frames) ++sizes[id.scene];
  std::vector<std::pair<int, int64_t>> order(sizes.begin(), sizes.end());
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<int64_t> load(static_cast<size_t>(std::max(count, 1)), 0);
  std::map<int, int> shard_of;
  for (const auto& [scene, size] : order) {
    const size_t best = static_cast<size_t>(std::min_element(load.begin(), load.end()) -
                                            load.begin());  // first minimum: lowest index
    load[best] += size;
    shard_of[scene] = static_cast<int>(best) + 1;
  }
  return shard_of;
}

ShardFrames SelectShard(const std::vector<FrameId>& frames, const ShardSpec& shard) {
  const std::map<int, int> shard_of = AssignSequences(frames, shard.count);
  ShardFrames out;
  for (const auto& [scene, index] : shard_of) {
    if (index == shard.index) out.sequences.push_back(scene);
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    if (shard_of.at(frames[i].scene) != shard.index) continue;
    out.frames.push_back(frames[i]);
    out.positions.push_back(static_cast<int64_t>(i));
  }
  return out;
}

std::string FrameOrderSha256(const std::vector<FrameId>& frames) {
  std::string text;
  for (const FrameId& id : frames) text += id.ToString() + "\n";
  return Sha256HexOfString(text);
}

ShardRecord MakeShardRecord(const ShardSpec& spec, const std::string& command,
                            const std::string& run_json, const std::vector<FrameId>& all_frames,
                            const ShardFrames& part, const DatasetIdentity& dataset) {
  json run = json::parse(run_json);
  std::string dataset_path = dataset.root;
  if (run.contains("dataset") && run["dataset"].is_string()) {
    if (dataset_path.empty()) dataset_path = run["dataset"].get<std::string>();
    run.erase("dataset");  // information only: the content below is what must match
  }
  if (!dataset_path.empty()) RelativizePaths(run, RootForms(dataset_path));
  if (!dataset.model_sha256.empty()) run["models_sha256"] = dataset.model_sha256;
  run["command"] = command;
  run["frame_count"] = static_cast<int64_t>(all_frames.size());
  run["frame_list_sha256"] = FrameListSha256(all_frames);
  run["frame_order_sha256"] = FrameOrderSha256(all_frames);
  ShardRecord r;
  r.index = spec.index;
  r.count = spec.count;
  r.command = command;
  r.run = DumpJson(run);  // nlohmann::json keeps keys sorted: canonical
  r.run_fingerprint = Sha256HexOfString(r.run);
  r.dataset_path = dataset_path;
  r.sequences = part.sequences;
  r.frames = part.frames;
  r.positions = part.positions;
  return r;
}

std::string ShardRecordToJson(const ShardRecord& record) {
  nlohmann::ordered_json j;
  j["index"] = record.index;
  j["count"] = record.count;
  j["command"] = record.command;
  j["run_fingerprint"] = record.run_fingerprint;
  j["run"] = nlohmann::ordered_json::parse(record.run);
  if (!record.dataset_path.empty()) j["dataset_path"] = record.dataset_path;
  j["sequences"] = record.sequences;
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const FrameId& id : record.frames) frames.push_back(id.ToString());
  j["frames"] = std::move(frames);
  // Positions as [start, length] runs of consecutive positions: one run per sequence for a list
  // that keeps each sequence together.
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (size_t i = 0; i < record.positions.size();) {
    size_t k = i + 1;
    while (k < record.positions.size() && record.positions[k] == record.positions[k - 1] + 1) ++k;
    runs.push_back({record.positions[i], static_cast<int64_t>(k - i)});
    i = k;
  }
  j["positions"] = std::move(runs);
  return DumpJson(j);
}

ShardRecord ParseShardRecord(const std::string& json_text, const std::string& source,
                             const std::string& field) {
  const JsonFieldReader reader(source);
  json parsed;
  try {
    parsed = json::parse(json_text);
  } catch (const json::parse_error&) {
    reader.Fail(field, "expected a JSON object");
  }
  const json& j = reader.AsObject(parsed, field);
  const auto path = [&](const char* key) { return JsonFieldReader::Join(field, key); };
  ShardRecord r;
  const int64_t index = reader.Int(j, field, "index");
  const int64_t count = reader.Int(j, field, "count");
  if (count < 1 || count > std::numeric_limits<int>::max() || index < 1 || index > count) {
    reader.Fail(path("index"),
                fmt::format("expected 1 <= index <= count, got {}/{}", index, count));
  }
  r.index = static_cast<int>(index);
  r.count = static_cast<int>(count);
  r.command = reader.String(j, field, "command");
  r.run_fingerprint = reader.String(j, field, "run_fingerprint");
  r.run = reader.Object(j, field, "run").dump();
  if (Sha256HexOfString(r.run) != r.run_fingerprint) {
    reader.Fail(path("run_fingerprint"),
                "expected the SHA-256 of the run record (the file was edited)");
  }
  if (j.contains("dataset_path")) r.dataset_path = reader.String(j, field, "dataset_path");
  const json& sequences = reader.Array(j, field, "sequences");
  for (size_t i = 0; i < sequences.size(); ++i) {
    r.sequences.push_back(static_cast<int>(
        reader.AsInt(sequences[i], JsonFieldReader::Index(path("sequences"), i),
                     std::numeric_limits<int>::min(), std::numeric_limits<int>::max())));
  }
  const json& frames = reader.Array(j, field, "frames");
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string item = JsonFieldReader::Index(path("frames"), i);
    const std::optional<FrameId> id = FrameId::Parse(reader.AsString(frames[i], item));
    if (!id) reader.Expected(item, "a frame id 'SSSS/FFFFFF'", frames[i]);
    r.frames.push_back(*id);
  }
  const json& runs = reader.Array(j, field, "positions");
  for (size_t i = 0; i < runs.size(); ++i) {
    const json& run = runs[i];
    if (!run.is_array() || run.size() != 2 || !run[0].is_number_integer() ||
        !run[1].is_number_integer() || run[0].get<int64_t>() < 0 || run[1].get<int64_t>() < 1 ||
        run[1].get<int64_t>() > static_cast<int64_t>(r.frames.size())) {
      reader.Expected(JsonFieldReader::Index(path("positions"), i),
                      "[start >= 0, length >= 1], a run of positions", run);
    }
    for (int64_t k = 0; k < run[1].get<int64_t>(); ++k) {
      r.positions.push_back(run[0].get<int64_t>() + k);
    }
    if (r.positions.size() > r.frames.size()) break;
  }
  if (r.positions.size() != r.frames.size()) {
    reader.Fail(path("positions"), fmt::format("expected {} positions (one per frame), got {}",
                                               r.frames.size(), r.positions.size()));
  }
  return r;
}

std::string ShardSidecarJson(const ShardRecord& record, const std::string& output_name) {
  nlohmann::ordered_json j;
  j["schema"] = kShardSidecarSchema;
  j["output"] = output_name;
  j["shard"] = nlohmann::ordered_json::parse(ShardRecordToJson(record));
  return DumpJson(j, 1) + "\n";
}

ShardRecord ReadShardSidecar(const std::string& path) {
  const json j = ParseJsonStrict(ReadFileToString(path), path);
  const JsonFieldReader r(path);
  if (!j.is_object()) r.Expected("", fmt::format("a {} object", kShardSidecarSchema), j);
  const std::string schema = r.String(j, "", "schema");
  if (schema != kShardSidecarSchema) {
    r.Fail("schema", fmt::format("expected '{}', got '{}'", kShardSidecarSchema, schema));
  }
  return ParseShardRecord(r.Object(j, "", "shard").dump(), path, "shard");
}

std::string RunDifference(const std::string& run, const std::string& other_run,
                          const std::string& other_source) {
  std::string here;
  std::string there;
  const std::string path =
      FirstDifference(json::parse(run), json::parse(other_run), "", &here, &there);
  if (path.empty()) return "";
  return fmt::format("field '{}': {} here, {} in {}", path, here, there, other_source);
}

}  // namespace posebench
