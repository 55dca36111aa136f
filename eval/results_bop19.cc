#include "eval/results_bop19.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/text.h"

namespace posebench {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using Reader = JsonFieldReader;

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

double ReadError(const Reader& r, const json& v, const std::string& path) {
  if (v.is_null()) return std::numeric_limits<double>::infinity();
  return r.AsNumber(v, path);
}

int KeyInt(const Reader& r, const std::string& key, const std::string& path) {
  const std::optional<long long> value = ParseInt(key);
  if (!value) r.Fail(path, "expected an obj_id key");
  return static_cast<int>(*value);
}

}  // namespace

ordered_json Bop19RecordJson(const Bop19Record& record) {
  const Bop19Scores& s = record.scores;
  ordered_json metrics = ordered_json::object();
  for (const Bop19MetricScore& m : s.metrics) {
    ordered_json objects = ordered_json::object();
    for (const auto& [obj_id, ar] : m.object_average_recall) {
      objects[std::to_string(obj_id)] =
          ordered_json{{"average_recall", ar}, {"targets", m.object_targets.at(obj_id)}};
    }
    metrics[m.name] = ordered_json{{"average_recall", m.average_recall},
                                   {"thresholds", m.thresholds},
                                   {"settings", m.settings},
                                   {"recalls", m.recalls},
                                   {"tp_counts", m.tp_counts},
                                   {"targets", m.targets},
                                   {"objects", std::move(objects)}};
  }
  ordered_json estimates = ordered_json::array();
  for (const Bop19EstimateErrors& e : record.estimates) {
    ordered_json item{{"scene", e.frame.scene}, {"frame", e.frame.frame},
                      {"obj_id", e.obj_id},     {"est_id", e.est_id},
                      {"score", e.score},       {"csv_row", e.csv_row},
                      {"gt_ids", e.gt_ids},     {"gt_visib_fracts", e.gt_visib_fracts}};
    for (const auto& [name, per_gt] : e.errors) {
      ordered_json values = ordered_json::array();
      for (const std::vector<double>& v : per_gt) {
        if (v.size() == 1) {
          values.push_back(Number(v[0]));
        } else {
          ordered_json list = ordered_json::array();
          for (const double x : v) list.push_back(Number(x));
          values.push_back(std::move(list));
        }
      }
      item[name] = std::move(values);
    }
    estimates.push_back(std::move(item));
  }
  ordered_json out = ordered_json::object();
  if (!record.dataset.empty()) out["dataset"] = record.dataset;  // absent: older files stay
  out["image_width"] = record.image_width;
  if (record.vsd_delta_mm > 0.0) out["vsd_delta_mm"] = record.vsd_delta_mm;
  out["max_sym_disc_step"] = record.max_sym_disc_step;
  out["images"] = s.images;
  out["average_recall"] =
      s.average_recall ? ordered_json(*s.average_recall) : ordered_json(nullptr);
  out["time_per_image_s"] = s.time_per_image_s;
  out["metrics"] = std::move(metrics);
  out["estimates"] = std::move(estimates);
  return out;
}

Bop19Record ReadBop19Record(const Reader& r, const json& j, const std::string& path) {
  Bop19Record record;
  if (Reader::Has(j, "dataset")) record.dataset = r.String(j, path, "dataset");
  record.image_width = r.Number(j, path, "image_width");
  if (Reader::Has(j, "vsd_delta_mm")) record.vsd_delta_mm = r.Number(j, path, "vsd_delta_mm");
  record.max_sym_disc_step = r.Number(j, path, "max_sym_disc_step");
  Bop19Scores& s = record.scores;
  s.images = static_cast<int>(r.Int(j, path, "images"));
  s.average_recall = r.NullableNumber(j, path, "average_recall");
  s.time_per_image_s = r.Number(j, path, "time_per_image_s");
  const json& metrics = r.Object(j, path, "metrics");
  const std::string mpath = Reader::Join(path, "metrics");
  for (const auto& [name, jm] : metrics.items()) {
    const std::string p = Reader::Join(mpath, name);
    Bop19MetricScore m;
    m.name = name;
    m.average_recall = r.Number(jm, p, "average_recall");
    const json& th = r.Array(jm, p, "thresholds");
    m.thresholds = r.AsNumbers(th, Reader::Join(p, "thresholds"), th.size());
    m.settings = static_cast<int>(r.Int(jm, p, "settings", 1));
    const json& rec = r.Array(jm, p, "recalls");
    m.recalls = r.AsNumbers(rec, Reader::Join(p, "recalls"), rec.size());
    for (const json& tp : r.Array(jm, p, "tp_counts")) {
      m.tp_counts.push_back(static_cast<int>(r.AsInt(tp, Reader::Join(p, "tp_counts"), 0)));
    }
    m.targets = static_cast<int>(r.Int(jm, p, "targets"));
    const json& objects = r.Object(jm, p, "objects");
    for (const auto& [key, jo] : objects.items()) {
      const std::string op = Reader::Join(Reader::Join(p, "objects"), key);
      const int obj_id = KeyInt(r, key, op);
      m.object_average_recall[obj_id] = r.Number(jo, op, "average_recall");
      m.object_targets[obj_id] = static_cast<int>(r.Int(jo, op, "targets"));
    }
    s.metrics.push_back(std::move(m));
  }
  // The file's order (nlohmann::json reads keys sorted): vsd, mssd, mspd, as ScoreBop19 is asked.
  const auto rank = [](const std::string& name) {
    return name == "vsd" ? 0 : name == "mssd" ? 1 : name == "mspd" ? 2 : 3;
  };
  std::stable_sort(s.metrics.begin(), s.metrics.end(),
                   [&](const Bop19MetricScore& a, const Bop19MetricScore& b) {
                     return rank(a.name) < rank(b.name);
                   });
  const json& estimates = r.Array(j, path, "estimates");
  for (size_t k = 0; k < estimates.size(); ++k) {
    const json& je = estimates[k];
    const std::string ep = Reader::Index(Reader::Join(path, "estimates"), k);
    Bop19EstimateErrors e;
    e.frame.scene = static_cast<int>(r.Int(je, ep, "scene"));
    e.frame.frame = static_cast<int>(r.Int(je, ep, "frame"));
    e.obj_id = static_cast<int>(r.Int(je, ep, "obj_id"));
    e.est_id = static_cast<int>(r.Int(je, ep, "est_id"));
    e.score = r.Number(je, ep, "score");
    e.csv_row = static_cast<int>(r.Int(je, ep, "csv_row"));
    for (const json& g : r.Array(je, ep, "gt_ids")) {
      e.gt_ids.push_back(static_cast<int>(r.AsInt(g, Reader::Join(ep, "gt_ids"), 0)));
    }
    const json& vis = r.Array(je, ep, "gt_visib_fracts");
    e.gt_visib_fracts = r.AsNumbers(vis, Reader::Join(ep, "gt_visib_fracts"), vis.size());
    for (const Bop19MetricScore& m : s.metrics) {
      const json& values = r.Array(je, ep, m.name);
      const std::string vp = Reader::Join(ep, m.name);
      if (values.size() != e.gt_ids.size()) {
        r.Fail(vp, "expected one value per gt_ids entry");
      }
      std::vector<std::vector<double>>& per_gt = e.errors[m.name];
      for (size_t g = 0; g < values.size(); ++g) {
        const std::string gp = Reader::Index(vp, g);
        if (values[g].is_array()) {
          std::vector<double> v;
          for (size_t i = 0; i < values[g].size(); ++i) {
            v.push_back(ReadError(r, values[g][i], Reader::Index(gp, i)));
          }
          per_gt.push_back(std::move(v));
        } else {
          per_gt.push_back({ReadError(r, values[g], gp)});
        }
      }
    }
    record.estimates.push_back(std::move(e));
  }
  return record;
}

}  // namespace posebench
