#include "eval/results.h"

#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/text.h"

namespace posebench {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json RowJson(const SummaryRow& r) {
  return ordered_json{
      {"n", r.n},
      {"misses", r.misses},
      {"invalid", r.invalid},
      {"add_auc", r.add_auc},
      {"adds_auc", r.adds_auc},
      {"add_or_adds_auc", r.add_or_adds_auc},
      {"add_lt_2cm", r.add_lt_2cm},
      {"adds_lt_2cm", r.adds_lt_2cm},
      {"add_or_adds_lt_01d",
       r.add_or_adds_lt_01d ? ordered_json(*r.add_or_adds_lt_01d) : ordered_json(nullptr)}};
}

ordered_json RowsJson(const SummaryRows& rows) {
  ordered_json out = ordered_json::object();
  for (const auto& [object, row] : rows) out[object] = RowJson(row);
  return out;
}

// Reads fields with errors that name the source and the JSON path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& expected) const {
    throw InputError(source_, fmt::format("field '{}'", path), expected);
  }
  const json& Field(const json& object, const std::string& path, const char* key) const {
    if (!object.is_object()) Fail(path, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) Fail(Join(path, key), "missing");
    return *it;
  }
  std::string String(const json& object, const std::string& path, const char* key) const {
    const json& v = Field(object, path, key);
    if (!v.is_string())
      Fail(Join(path, key), fmt::format("expected a string, got {}", v.type_name()));
    return v.get<std::string>();
  }
  int64_t Int(const json& object, const std::string& path, const char* key) const {
    const json& v = Field(object, path, key);
    if (!v.is_number_integer())
      Fail(Join(path, key), fmt::format("expected an integer, got {}", v.type_name()));
    return v.get<int64_t>();
  }
  double Double(const json& object, const std::string& path, const char* key) const {
    const json& v = Field(object, path, key);
    if (!v.is_number())
      Fail(Join(path, key), fmt::format("expected a number, got {}", v.type_name()));
    return v.get<double>();
  }
  // A number, or null for +inf.
  double Error(const json& object, const std::string& path, const char* key) const {
    const json& v = Field(object, path, key);
    if (v.is_null()) return std::numeric_limits<double>::infinity();
    if (!v.is_number() || v.get<double>() < 0.0) {
      Fail(Join(path, key), "expected a non-negative number or null (infinite)");
    }
    return v.get<double>();
  }
  static std::string Join(const std::string& path, const char* key) {
    return path.empty() ? std::string(key) : path + "." + key;
  }

 private:
  std::string source_;
};

SummaryRow ReadRow(const Reader& r, const json& j, const std::string& path) {
  SummaryRow row;
  row.n = r.Int(j, path, "n");
  row.misses = r.Int(j, path, "misses");
  row.invalid = r.Int(j, path, "invalid");
  row.add_auc = r.Double(j, path, "add_auc");
  row.adds_auc = r.Double(j, path, "adds_auc");
  row.add_or_adds_auc = r.Double(j, path, "add_or_adds_auc");
  row.add_lt_2cm = r.Double(j, path, "add_lt_2cm");
  row.adds_lt_2cm = r.Double(j, path, "adds_lt_2cm");
  // Added after the first files were written: absent or null means not known.
  const auto lt01d = j.find("add_or_adds_lt_01d");
  if (lt01d != j.end() && !lt01d->is_null()) {
    row.add_or_adds_lt_01d = r.Double(j, path, "add_or_adds_lt_01d");
  }
  return row;
}

SummaryRows ReadRows(const Reader& r, const json& j, const std::string& path) {
  if (!j.is_object()) r.Fail(path, "expected an object");
  SummaryRows rows;
  for (const auto& [object, row] : j.items()) rows[object] = ReadRow(r, row, path + "." + object);
  return rows;
}

InstanceStatus ParseStatus(const Reader& r, const std::string& text, const std::string& path) {
  for (InstanceStatus s :
       {InstanceStatus::kMatched, InstanceStatus::kMissed, InstanceStatus::kInvalid}) {
    if (text == InstanceStatusName(s)) return s;
  }
  r.Fail(path, fmt::format("expected 'matched', 'missed' or 'invalid', got '{}'", text));
}

}  // namespace

const MethodResult* ResultsFile::FindMethod(const std::string& name) const {
  for (const MethodResult& m : methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

void WriteResultsJson(const ResultsFile& results, std::ostream& out) {
  ordered_json root;
  root["schema"] = results.schema;
  const ResultsProvenance& p = results.provenance;
  root["provenance"] = ordered_json{{"posebench_version", p.posebench_version},
                                    {"created", p.created},
                                    {"dataset", p.dataset},
                                    {"layout", p.layout},
                                    {"frames", p.frames},
                                    {"frame_count", p.frame_count},
                                    {"missing_frames", p.missing_frames},
                                    {"command_line", p.command_line}};
  root["options"] =
      ordered_json{{"max_threshold_m", results.options.max_threshold},
                   {"symmetric", ordered_json{{"name", results.options.symmetric.name},
                                              {"objects", results.options.symmetric.objects}}},
                   {"auc_kind", AucKindName(results.options.auc_kind)},
                   {"by_scene", results.options.by_scene},
                   {"diameter_m", results.options.diameter_m}};
  ordered_json methods = ordered_json::array();
  for (const MethodResult& m : results.methods) {
    ordered_json method;
    method["name"] = m.name;
    method["spec"] = m.spec;
    method["duplicate_policy"] = m.duplicate_policy;
    method["events"] = ordered_json{{"estimates", m.events.estimates},
                                    {"duplicates", m.events.duplicates},
                                    {"ignored_estimates", m.events.ignored_estimates},
                                    {"invalid_estimates", m.events.invalid_estimates},
                                    {"missing_frames", m.events.missing_frames}};
    method["summary"] = RowsJson(m.summary.rows);
    if (results.options.by_scene) {
      ordered_json scenes = ordered_json::object();
      for (const auto& [scene, rows] : m.summary.by_scene) {
        scenes[fmt::format("{:04d}", scene)] = RowsJson(rows);
      }
      method["summary_by_scene"] = std::move(scenes);
    }
    const MeanOfObjects& mean = m.summary.mean_of_objects;
    method["mean_of_objects"] = ordered_json{{"objects", mean.objects},
                                             {"add_auc", mean.add_auc},
                                             {"adds_auc", mean.adds_auc},
                                             {"add_or_adds_auc", mean.add_or_adds_auc}};
    ordered_json instances = ordered_json::array();
    for (const InstanceRecord& r : m.instances) {
      instances.push_back(ordered_json{{"scene", r.frame.scene},
                                       {"frame", r.frame.frame},
                                       {"object", r.object},
                                       {"class", r.class_index},
                                       {"status", InstanceStatusName(r.status)},
                                       {"add", Number(r.errors.add)},
                                       {"adds", Number(r.errors.adds)},
                                       {"rot_err_deg", Number(r.errors.rot_err_deg)},
                                       {"trans_err_m", Number(r.errors.trans_err_m)},
                                       {"proj_err_px", Number(r.errors.proj_err_px)},
                                       {"score", r.score},
                                       {"visible_fraction", r.visible_fraction}});
    }
    method["instances"] = std::move(instances);
    methods.push_back(std::move(method));
  }
  root["methods"] = std::move(methods);
  // nlohmann writes doubles with the shortest text that round-trips (full precision).
  out << root.dump(1) << '\n';
}

ResultsFile ReadResultsJson(std::istream& in, const std::string& source) {
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(source, fmt::format("byte {}", e.byte), "expected valid JSON");
  }
  const Reader r(source);
  ResultsFile results;
  results.schema = r.String(root, "", "schema");
  if (results.schema != kResultsSchema) {
    r.Fail("schema", fmt::format("expected '{}', got '{}'", kResultsSchema, results.schema));
  }
  const json& p = r.Field(root, "", "provenance");
  ResultsProvenance& prov = results.provenance;
  prov.posebench_version = r.String(p, "provenance", "posebench_version");
  prov.created = r.String(p, "provenance", "created");
  prov.dataset = r.String(p, "provenance", "dataset");
  prov.layout = r.String(p, "provenance", "layout");
  prov.frames = r.String(p, "provenance", "frames");
  prov.frame_count = r.Int(p, "provenance", "frame_count");
  prov.missing_frames = r.Int(p, "provenance", "missing_frames");
  prov.command_line = r.String(p, "provenance", "command_line");
  const json& o = r.Field(root, "", "options");
  results.options.max_threshold = r.Double(o, "options", "max_threshold_m");
  const json& sym = r.Field(o, "options", "symmetric");
  results.options.symmetric.name = r.String(sym, "options.symmetric", "name");
  const json& sym_objects = r.Field(sym, "options.symmetric", "objects");
  if (!sym_objects.is_array()) r.Fail("options.symmetric.objects", "expected an array of names");
  for (const json& name : sym_objects) {
    if (!name.is_string()) r.Fail("options.symmetric.objects", "expected an array of names");
    results.options.symmetric.objects.insert(name.get<std::string>());
  }
  // auc_kind, by_scene and diameter_m came later: absent means the earlier behaviour.
  if (o.contains("auc_kind")) {
    const std::string kind = r.String(o, "options", "auc_kind");
    const std::optional<AucKind> parsed = ParseAucKind(kind);
    if (!parsed) {
      r.Fail("options.auc_kind", fmt::format("expected 'toolbox' or 'exact-area', got '{}'", kind));
    }
    results.options.auc_kind = *parsed;
  }
  if (o.contains("by_scene")) {
    const json& by = o["by_scene"];
    if (!by.is_boolean()) r.Fail("options.by_scene", "expected true or false");
    results.options.by_scene = by.get<bool>();
  }
  if (o.contains("diameter_m")) {
    const json& diameters = o["diameter_m"];
    if (!diameters.is_object()) r.Fail("options.diameter_m", "expected an object");
    for (const auto& [object, value] : diameters.items()) {
      if (!value.is_number() || !(value.get<double>() > 0.0)) {
        r.Fail("options.diameter_m." + object, "expected a positive number (metres)");
      }
      results.options.diameter_m[object] = value.get<double>();
    }
  }
  const json& methods = r.Field(root, "", "methods");
  if (!methods.is_array()) r.Fail("methods", "expected an array");
  for (size_t i = 0; i < methods.size(); ++i) {
    const json& jm = methods[i];
    const std::string path = fmt::format("methods[{}]", i);
    MethodResult m;
    m.name = r.String(jm, path, "name");
    m.spec = r.String(jm, path, "spec");
    m.duplicate_policy = r.String(jm, path, "duplicate_policy");
    const json& ev = r.Field(jm, path, "events");
    const std::string ev_path = path + ".events";
    m.events.estimates = r.Int(ev, ev_path, "estimates");
    m.events.duplicates = r.Int(ev, ev_path, "duplicates");
    m.events.ignored_estimates = r.Int(ev, ev_path, "ignored_estimates");
    m.events.invalid_estimates = r.Int(ev, ev_path, "invalid_estimates");
    m.events.missing_frames = r.Int(ev, ev_path, "missing_frames");
    m.summary.rows = ReadRows(r, r.Field(jm, path, "summary"), path + ".summary");
    if (jm.contains("summary_by_scene")) {
      const json& scenes = jm["summary_by_scene"];
      const std::string scenes_path = path + ".summary_by_scene";
      if (!scenes.is_object()) r.Fail(scenes_path, "expected an object");
      for (const auto& [key, rows] : scenes.items()) {
        const std::optional<long long> scene = ParseInt(key);
        if (!scene || *scene < 0) r.Fail(scenes_path + "." + key, "expected a scene number key");
        m.summary.by_scene[static_cast<int>(*scene)] = ReadRows(r, rows, scenes_path + "." + key);
      }
    }
    const json& mean = r.Field(jm, path, "mean_of_objects");
    const std::string mean_path = path + ".mean_of_objects";
    m.summary.mean_of_objects.objects = static_cast<int>(r.Int(mean, mean_path, "objects"));
    m.summary.mean_of_objects.add_auc = r.Double(mean, mean_path, "add_auc");
    m.summary.mean_of_objects.adds_auc = r.Double(mean, mean_path, "adds_auc");
    m.summary.mean_of_objects.add_or_adds_auc = r.Double(mean, mean_path, "add_or_adds_auc");
    const json& instances = r.Field(jm, path, "instances");
    if (!instances.is_array()) r.Fail(path + ".instances", "expected an array");
    m.instances.reserve(instances.size());
    for (size_t k = 0; k < instances.size(); ++k) {
      const json& ji = instances[k];
      const std::string ipath = fmt::format("{}.instances[{}]", path, k);
      InstanceRecord rec;
      rec.frame.scene = static_cast<int>(r.Int(ji, ipath, "scene"));
      rec.frame.frame = static_cast<int>(r.Int(ji, ipath, "frame"));
      rec.object = r.String(ji, ipath, "object");
      rec.class_index = static_cast<int>(r.Int(ji, ipath, "class"));
      rec.status = ParseStatus(r, r.String(ji, ipath, "status"), ipath + ".status");
      rec.errors.add = r.Error(ji, ipath, "add");
      rec.errors.adds = r.Error(ji, ipath, "adds");
      rec.errors.rot_err_deg = r.Error(ji, ipath, "rot_err_deg");
      rec.errors.trans_err_m = r.Error(ji, ipath, "trans_err_m");
      rec.errors.proj_err_px = r.Error(ji, ipath, "proj_err_px");
      rec.score = r.Double(ji, ipath, "score");
      rec.visible_fraction = r.Double(ji, ipath, "visible_fraction");
      m.instances.push_back(std::move(rec));
    }
    results.methods.push_back(std::move(m));
  }
  return results;
}

ResultsFile ReadResultsJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  return ReadResultsJson(in, path);
}

}  // namespace posebench
