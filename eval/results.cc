#include "eval/results.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_fields.h"
#include "core/json_input.h"
#include "core/json_output.h"
#include "core/text.h"
#include "eval/sha256.h"

namespace posebench {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

// {"q_wxyz": [w, x, y, z], "t_m": [x, y, z]} with w >= 0, or null.
ordered_json EstimateJson(const InstanceRecord& r) {
  if (!r.cam_from_model_est) return ordered_json(nullptr);
  const Eigen::Vector3d& t = r.cam_from_model_est->translation;
  return ordered_json{{"q_wxyz", r.est_q_wxyz},
                      {"t_m", std::array<double, 3>{t.x(), t.y(), t.z()}}};
}

ordered_json RowJson(const SummaryRow& r) {
  ordered_json row{{"n", r.n},
                   {"misses", r.misses},
                   {"invalid", r.invalid},
                   {"add_auc", r.add_auc},
                   {"adds_auc", r.adds_auc},
                   {"add_or_adds_auc", r.add_or_adds_auc},
                   {"add_lt_2cm", r.add_lt_2cm},
                   {"adds_lt_2cm", r.adds_lt_2cm},
                   {"add_or_adds_lt_01d", r.add_or_adds_lt_01d ? ordered_json(*r.add_or_adds_lt_01d)
                                                               : ordered_json(nullptr)}};
  // Optional (docs/results-format.md, "Confidence intervals"): only with a bootstrap.
  if (!r.ci.empty()) {
    ordered_json ci = ordered_json::object();
    for (const auto& [metric, interval] : r.ci) {
      ci[SummaryMetricName(metric)] = ordered_json::array({interval.lo, interval.hi});
    }
    row["ci"] = std::move(ci);
  }
  return row;
}

ordered_json RowsJson(const SummaryRows& rows) {
  ordered_json out = ordered_json::object();
  for (const auto& [object, row] : rows) out[object] = RowJson(row);
  return out;
}

using Reader = JsonFieldReader;

// A number, or null for +inf.
double ReadError(const Reader& r, const json& object, const std::string& path, const char* key) {
  const json& v = r.Field(object, path, key);
  if (v.is_null()) return std::numeric_limits<double>::infinity();
  if (!v.is_number() || v.get<double>() < 0.0) {
    r.Expected(Reader::Join(path, key), "a non-negative number or null (infinite)", v);
  }
  return v.get<double>();
}

// "estimate": {"q_wxyz": [4 numbers], "t_m": [3 numbers]} or null (none).
// Sets the record's estimate; the quaternion is kept as read (InstanceRecord::est_q_wxyz).
void ReadEstimate(const Reader& r, const json& object, const std::string& path,
                  InstanceRecord& rec) {
  const json& v = r.Field(object, path, "estimate");
  if (v.is_null()) return;
  const std::string epath = Reader::Join(path, "estimate");
  const std::vector<double> q = r.Numbers(v, epath, "q_wxyz", 4);
  const std::vector<double> t = r.Numbers(v, epath, "t_m", 3);
  const PoseOrDefect pose =
      Rigid3FromQuaternion({q[0], q[1], q[2], q[3]}, Eigen::Vector3d(t[0], t[1], t[2]));
  if (!pose.ok()) {
    r.Fail(epath, fmt::format("expected a finite pose with a non-zero quaternion ({})",
                              PoseDefectName(pose.defect)));
  }
  rec.cam_from_model_est = pose.pose;
  rec.est_q_wxyz = {q[0], q[1], q[2], q[3]};
}

SummaryRow ReadRow(const Reader& r, const json& j, const std::string& path) {
  SummaryRow row;
  row.n = r.Int(j, path, "n");
  row.misses = r.Int(j, path, "misses");
  row.invalid = r.Int(j, path, "invalid");
  row.add_auc = r.Number(j, path, "add_auc");
  row.adds_auc = r.Number(j, path, "adds_auc");
  row.add_or_adds_auc = r.Number(j, path, "add_or_adds_auc");
  row.add_lt_2cm = r.Number(j, path, "add_lt_2cm");
  row.adds_lt_2cm = r.Number(j, path, "adds_lt_2cm");
  // Added after the first files were written: absent or null means not known.
  row.add_or_adds_lt_01d = r.NullableNumber(j, path, "add_or_adds_lt_01d");
  // Optional: the bootstrap intervals, [lo, hi] per metric name.
  if (const json* ci = r.Find(j, path, "ci")) {
    const std::string ci_path = Reader::Join(path, "ci");
    if (!ci->is_object()) r.Expected(ci_path, "an object of [lo, hi] pairs", *ci);
    for (const auto& [name, pair] : ci->items()) {
      const std::optional<SummaryMetric> metric = ParseSummaryMetric(name);
      if (!metric || name != SummaryMetricName(*metric)) {
        r.Fail(Reader::Join(ci_path, name),
               fmt::format("expected a metric name ({})", SummaryMetricNames()));
      }
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number() ||
          !(pair[0].get<double>() <= pair[1].get<double>())) {
        r.Expected(Reader::Join(ci_path, name), "[lo, hi], two numbers with lo <= hi", pair);
      }
      row.ci[*metric] = {pair[0].get<double>(), pair[1].get<double>()};
    }
  }
  return row;
}

SummaryRows ReadRows(const Reader& r, const json& j, const std::string& path) {
  r.AsObject(j, path);
  SummaryRows rows;
  for (const auto& [object, row] : j.items()) {
    rows[object] = ReadRow(r, row, Reader::Join(path, object));
  }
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

std::string FrameListSha256(std::vector<FrameId> frames) {
  std::sort(frames.begin(), frames.end(), [](const FrameId& a, const FrameId& b) {
    return a.scene != b.scene ? a.scene < b.scene : a.frame < b.frame;
  });
  std::string text;
  for (const FrameId& id : frames) text += id.ToString() + "\n";
  return Sha256HexOfString(text);
}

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
                                    {"frame_list_sha256", p.frame_list_sha256},
                                    {"missing_frames", p.missing_frames},
                                    {"missing_frame_list", p.missing_frame_list},
                                    {"command_line", p.command_line}};
  if (p.shard) root["provenance"]["shard"] = ordered_json::parse(ShardRecordToJson(*p.shard));
  if (p.merged_shards > 0) {
    root["provenance"]["merged_from"] =
        ordered_json{{"shards", p.merged_shards}, {"run_fingerprint", p.merged_run_fingerprint}};
  }
  root["options"] =
      ordered_json{{"max_threshold_m", results.options.max_threshold},
                   {"symmetric", ordered_json{{"name", results.options.symmetric.name},
                                              {"objects", results.options.symmetric.objects}}},
                   {"auc_kind", AucKindName(results.options.auc_kind)},
                   {"rotations", RotationModeName(results.rotations)},
                   {"allow_missing", results.allow_missing},
                   {"by_scene", results.options.by_scene},
                   {"diameter_m", results.options.diameter_m}};
  const BootstrapOptions& boot = results.options.bootstrap;
  if (boot.Enabled()) {
    root["options"]["bootstrap"] = ordered_json{{"resamples", boot.resamples},
                                                {"unit", BootstrapUnitName(boot.unit)},
                                                {"block_frames", boot.block_frames},
                                                {"seed", boot.seed},
                                                {"confidence", boot.confidence}};
  }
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
      ordered_json record{{"scene", r.frame.scene},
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
                          {"visible_fraction", r.visible_fraction}};
      if (results.HasEstimates()) record["estimate"] = EstimateJson(r);
      instances.push_back(std::move(record));
    }
    method["instances"] = std::move(instances);
    methods.push_back(std::move(method));
  }
  root["methods"] = std::move(methods);
  // nlohmann writes doubles with the shortest text that round-trips (full precision).
  // Paths in provenance are bytes, not always UTF-8: invalid bytes become U+FFFD rather than an
  // exception (names are checked at input: ParseMethodSpec, ObjectClasses::Read).
  out << DumpJson(root, 1) << '\n';
}

ResultsFile ReadResultsJson(std::istream& in, const std::string& source) {
  const json root = ReadJsonStrict(in, source);
  const Reader r(source);
  ResultsFile results;
  results.schema = r.String(root, "", "schema");
  if (results.schema != kResultsSchema && results.schema != kResultsSchemaV1) {
    r.Fail("schema", fmt::format("expected '{}' (or the older '{}'), got '{}'", kResultsSchema,
                                 kResultsSchemaV1, results.schema));
  }
  const json& p = r.Object(root, "", "provenance");
  ResultsProvenance& prov = results.provenance;
  prov.posebench_version = r.String(p, "provenance", "posebench_version");
  prov.created = r.String(p, "provenance", "created");
  prov.dataset = r.String(p, "provenance", "dataset");
  prov.layout = r.String(p, "provenance", "layout");
  prov.frames = r.String(p, "provenance", "frames");
  prov.frame_count = r.Int(p, "provenance", "frame_count");
  if (auto sha = r.OptionalString(p, "provenance", "frame_list_sha256")) {
    prov.frame_list_sha256 = *sha;
  }
  prov.missing_frames = r.Int(p, "provenance", "missing_frames");
  if (r.Has(p, "missing_frame_list")) {
    prov.missing_frame_list = r.Strings(p, "provenance", "missing_frame_list");
    if (static_cast<int64_t>(prov.missing_frame_list.size()) != prov.missing_frames) {
      r.Fail("provenance.missing_frame_list",
             fmt::format("expected {} frame ids (provenance.missing_frames), got {}",
                         prov.missing_frames, prov.missing_frame_list.size()));
    }
  }
  prov.command_line = r.String(p, "provenance", "command_line");
  if (const json* shard = r.Find(p, "provenance", "shard")) {
    prov.shard = ParseShardRecord(shard->dump(), source, "provenance.shard");
  }
  if (r.Has(p, "merged_from")) {
    const json& m = r.Object(p, "provenance", "merged_from");
    prov.merged_shards = static_cast<int>(r.Int(m, "provenance.merged_from", "shards"));
    prov.merged_run_fingerprint = r.String(m, "provenance.merged_from", "run_fingerprint");
  }
  const json& o = r.Object(root, "", "options");
  results.options.max_threshold = r.Number(o, "options", "max_threshold_m");
  const json& sym = r.Object(o, "options", "symmetric");
  results.options.symmetric.name = r.String(sym, "options.symmetric", "name");
  for (std::string& name : r.Strings(sym, "options.symmetric", "objects")) {
    results.options.symmetric.objects.insert(std::move(name));
  }
  // auc_kind, by_scene and diameter_m came later: absent means the earlier behaviour.
  if (auto kind = r.OptionalString(o, "options", "auc_kind")) {
    const std::optional<AucKind> parsed = ParseAucKind(*kind);
    if (!parsed) {
      r.Fail("options.auc_kind",
             fmt::format("expected 'toolbox' or 'exact-area', got '{}'", *kind));
    }
    results.options.auc_kind = *parsed;
  }
  // rotations came later too: absent means "as-stored".
  if (auto mode = r.OptionalString(o, "options", "rotations")) {
    if (*mode == RotationModeName(RotationMode::kAsStored)) {
      results.rotations = RotationMode::kAsStored;
    } else if (*mode == RotationModeName(RotationMode::kNearestRotation)) {
      results.rotations = RotationMode::kNearestRotation;
    } else {
      r.Fail("options.rotations",
             fmt::format("expected 'as-stored' or 'nearest-rotation', got '{}'", *mode));
    }
  }
  if (auto by = r.OptionalBool(o, "options", "by_scene")) results.options.by_scene = *by;
  if (r.Has(o, "diameter_m")) {
    const json& diameters = r.Object(o, "options", "diameter_m");
    for (const auto& [object, value] : diameters.items()) {
      if (!value.is_number() || !(value.get<double>() > 0.0)) {
        r.Expected("options.diameter_m." + object, "a positive number (metres)", value);
      }
      results.options.diameter_m[object] = value.get<double>();
    }
  }
  if (auto allow = r.OptionalBool(o, "options", "allow_missing")) results.allow_missing = *allow;
  // Optional: absent means no intervals were computed (resamples 0).
  results.options.bootstrap.resamples = 0;
  if (r.Has(o, "bootstrap")) {
    const json& b = r.Object(o, "options", "bootstrap");
    const std::string bpath = "options.bootstrap";
    BootstrapOptions& boot = results.options.bootstrap;
    boot.resamples = static_cast<int>(r.Int(b, bpath, "resamples"));
    const std::string unit = r.String(b, bpath, "unit");
    const std::optional<BootstrapUnit> parsed = ParseBootstrapUnit(unit);
    if (!parsed) {
      r.Fail(bpath + ".unit",
             fmt::format("expected block, sequence, frame or instance, got '{}'", unit));
    }
    boot.unit = *parsed;
    boot.block_frames = static_cast<int>(r.Int(b, bpath, "block_frames"));
    // A uint64_t: past the int64_t range of Int.
    const json& seed = r.Field(b, bpath, "seed");
    if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<int64_t>() >= 0)) {
      r.Expected(bpath + ".seed", "an integer >= 0", seed);
    }
    boot.seed = seed.get<uint64_t>();
    boot.confidence = r.Number(b, bpath, "confidence");
    std::string error;
    if (!boot.Check(&error)) r.Fail(bpath, error);
  }
  const json& methods = r.Array(root, "", "methods");
  for (size_t i = 0; i < methods.size(); ++i) {
    const json& jm = methods[i];
    const std::string path = Reader::Index("methods", i);
    MethodResult m;
    m.name = r.String(jm, path, "name");
    m.spec = r.String(jm, path, "spec");
    m.duplicate_policy = r.String(jm, path, "duplicate_policy");
    const json& ev = r.Object(jm, path, "events");
    const std::string ev_path = path + ".events";
    m.events.estimates = r.Int(ev, ev_path, "estimates");
    m.events.duplicates = r.Int(ev, ev_path, "duplicates");
    m.events.ignored_estimates = r.Int(ev, ev_path, "ignored_estimates");
    m.events.invalid_estimates = r.Int(ev, ev_path, "invalid_estimates");
    m.events.missing_frames = r.Int(ev, ev_path, "missing_frames");
    m.summary.rows = ReadRows(r, r.Object(jm, path, "summary"), path + ".summary");
    if (r.Has(jm, "summary_by_scene")) {
      const json& scenes = r.Object(jm, path, "summary_by_scene");
      const std::string scenes_path = path + ".summary_by_scene";
      for (const auto& [key, rows] : scenes.items()) {
        const std::optional<long long> scene = ParseInt(key);
        if (!scene || *scene < 0) r.Fail(scenes_path + "." + key, "expected a scene number key");
        m.summary.by_scene[static_cast<int>(*scene)] = ReadRows(r, rows, scenes_path + "." + key);
      }
    }
    const json& mean = r.Object(jm, path, "mean_of_objects");
    const std::string mean_path = path + ".mean_of_objects";
    m.summary.mean_of_objects.objects = static_cast<int>(r.Int(mean, mean_path, "objects"));
    m.summary.mean_of_objects.add_auc = r.Number(mean, mean_path, "add_auc");
    m.summary.mean_of_objects.adds_auc = r.Number(mean, mean_path, "adds_auc");
    m.summary.mean_of_objects.add_or_adds_auc = r.Number(mean, mean_path, "add_or_adds_auc");
    const json& instances = r.Array(jm, path, "instances");
    m.instances.reserve(instances.size());
    for (size_t k = 0; k < instances.size(); ++k) {
      const json& ji = instances[k];
      const std::string ipath = Reader::Index(path + ".instances", k);
      InstanceRecord rec;
      rec.frame.scene = static_cast<int>(r.Int(ji, ipath, "scene"));
      rec.frame.frame = static_cast<int>(r.Int(ji, ipath, "frame"));
      rec.object = r.String(ji, ipath, "object");
      rec.class_index = static_cast<int>(r.Int(ji, ipath, "class"));
      rec.status = ParseStatus(r, r.String(ji, ipath, "status"), ipath + ".status");
      rec.errors.add = ReadError(r, ji, ipath, "add");
      rec.errors.adds = ReadError(r, ji, ipath, "adds");
      rec.errors.rot_err_deg = ReadError(r, ji, ipath, "rot_err_deg");
      rec.errors.trans_err_m = ReadError(r, ji, ipath, "trans_err_m");
      rec.errors.proj_err_px = ReadError(r, ji, ipath, "proj_err_px");
      rec.score = r.Number(ji, ipath, "score");
      rec.visible_fraction = r.Number(ji, ipath, "visible_fraction");
      if (results.HasEstimates() && r.Has(ji, "estimate")) ReadEstimate(r, ji, ipath, rec);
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

ResultsArg ParseResultsArg(const std::string& text) {
  ResultsArg arg;
  arg.text = text;
  arg.path = text;
  const std::string syntax = fmt::format(
      "--results '{}': expected PATH, NAME=PATH or PATH:OLD=NEW[,OLD2=NEW2] "
      "(docs/results-format.md)",
      text);
  std::error_code ec;
  if (text.empty()) throw UsageError(syntax);
  if (std::filesystem::is_regular_file(text, ec)) return arg;
  const size_t colon = text.rfind(':');
  if (colon != std::string::npos && text.find('=', colon) != std::string::npos) {
    arg.path = text.substr(0, colon);
    for (std::string_view pair : Split(std::string_view(text).substr(colon + 1), ',')) {
      const size_t eq = pair.find('=');
      if (eq == std::string_view::npos) throw UsageError(syntax + ": a rename is OLD=NEW");
      const std::string old_name(Trim(pair.substr(0, eq)));
      const std::string new_name(Trim(pair.substr(eq + 1)));
      if (old_name.empty() || new_name.empty()) throw UsageError(syntax + ": empty OLD or NEW");
      // Method names go into results files, tables and JSON verdicts: UTF-8 text only.
      if (!IsValidUtf8(new_name)) throw UsageError(syntax + ": NEW is not UTF-8 text");
      arg.renames.emplace_back(old_name, new_name);
    }
  } else if (const size_t eq = text.find('='); eq != std::string::npos) {
    arg.name = std::string(Trim(std::string_view(text).substr(0, eq)));
    arg.path = text.substr(eq + 1);
    if (arg.name.empty()) throw UsageError(syntax + ": empty NAME");
    if (!IsValidUtf8(arg.name)) throw UsageError(syntax + ": NAME is not UTF-8 text");
  }
  if (arg.path.empty()) throw UsageError(syntax + ": empty PATH");
  return arg;
}

void ApplyRenames(const ResultsArg& arg, ResultsFile& file) {
  std::vector<std::string> names;
  for (const MethodResult& m : file.methods) names.push_back(m.name);
  if (!arg.name.empty()) {
    if (file.methods.size() != 1) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(arg.path, "field 'methods'",
                       fmt::format("NAME=PATH ('{}') renames a file's only method, but this file "
                                   "has {} ({}): use PATH:OLD=NEW",
                                   arg.text, file.methods.size(), list));
    }
    file.methods[0].name = arg.name;
    return;
  }
  std::set<std::string> renamed;
  for (const auto& [old_name, new_name] : arg.renames) {
    if (!renamed.insert(old_name).second) {
      throw UsageError(
          fmt::format("--results '{}': method '{}' is renamed twice", arg.text, old_name));
    }
    MethodResult* m = nullptr;
    for (MethodResult& candidate : file.methods) {
      if (candidate.name == old_name) m = &candidate;
    }
    if (m == nullptr) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(arg.path, fmt::format("method '{}'", old_name),
                       fmt::format("named by the rename '{}={}', but the file has no such method "
                                   "(methods: {}{})",
                                   old_name, new_name, list, DidYouMean(old_name, names)));
    }
  }
  // Renames apply at once (A=B,B=A swaps).
  for (size_t i = 0; i < file.methods.size(); ++i) {
    for (const auto& [old_name, new_name] : arg.renames) {
      if (names[i] == old_name) file.methods[i].name = new_name;
    }
  }
  std::set<std::string> seen;
  for (const MethodResult& m : file.methods) {
    if (!seen.insert(m.name).second) {
      throw InputError(
          arg.path, fmt::format("method '{}'", m.name),
          fmt::format("after the renames of '{}' two methods are called '{}'", arg.text, m.name));
    }
  }
}

static std::string BootstrapText(const BootstrapOptions& b) {
  if (!b.Enabled()) return "none";
  std::string unit = BootstrapUnitName(b.unit);
  if (b.unit == BootstrapUnit::kBlock) unit += fmt::format(" of {} frames", b.block_frames);
  return fmt::format("{} resamples of {}, seed {}, confidence {}", b.resamples, unit, b.seed,
                     b.confidence);
}

BootstrapOptions PairedBootstrapSettings(const ResultsFile& baseline, const ResultsFile& current,
                                         const std::string& baseline_source,
                                         const std::string& current_source) {
  const BootstrapOptions& b = baseline.options.bootstrap;
  const BootstrapOptions& c = current.options.bootstrap;
  if (b.Enabled() && c.Enabled() && !b.SameSettings(c)) {
    throw InputError(current_source, "field 'options.bootstrap'",
                     fmt::format("the bootstrap settings of {} ({}) for a paired test, got {} "
                                 "(evaluate both with the same --bootstrap, --bootstrap-unit, "
                                 "--bootstrap-block, --bootstrap-seed and --confidence)",
                                 baseline_source, BootstrapText(b), BootstrapText(c)));
  }
  if (b.Enabled()) return b;
  if (c.Enabled()) return c;
  return BootstrapOptions();
}

ResultsFile LoadResults(const ResultsArg& arg) {
  ResultsFile file = ReadResultsJson(arg.path);
  ApplyRenames(arg, file);
  return file;
}

}  // namespace posebench
