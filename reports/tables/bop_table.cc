// The BOP Challenge 2019 tables (BuildBop19Tables, reports/tables/tables.h) from the results
// files' "bop19" records (evaluate --metrics bop19).
#include <set>
#include <string>

#include "eval/bop19.h"
#include "reports/tables/tables.h"

namespace posebench {
namespace {

const char* const kMetricNames[] = {"vsd", "mssd", "mspd"};
const char* const kMetricLabels[] = {"AR_VSD", "AR_MSSD", "AR_MSPD"};

TableColumn Column(const std::string& method, const std::string& metric,
                   const std::string& unit = "") {
  TableColumn c;
  c.method = method;
  c.metric = metric;
  c.decimals = 3;
  c.unit = unit;
  return c;
}

}  // namespace

std::vector<Table> BuildBop19Tables(const MethodSet& methods) {
  std::vector<const ReportMethod*> scored;
  for (const ReportMethod& m : methods.methods()) {
    if (m.result.bop19) scored.push_back(&m);
  }
  if (scored.empty()) return {};
  // Which metrics any method has; VSD columns only when some method was scored with VSD.
  std::vector<int> present;
  for (int k = 0; k < 3; ++k) {
    for (const ReportMethod* m : scored) {
      if (m->result.bop19->scores.Find(kMetricNames[k]) != nullptr) {
        present.push_back(k);
        break;
      }
    }
  }
  bool any_ar = false;
  for (const ReportMethod* m : scored) any_ar |= m->result.bop19->scores.average_recall.has_value();

  Table summary;
  summary.id = "bop19";
  summary.title = "BOP Challenge 2019: Average Recall (bop_toolkit eval_bop19_pose.py)";
  summary.row_header = "Method";
  for (const ReportMethod* m : scored) summary.rows.push_back(m->name);
  summary.columns.push_back(Column("", "AR"));
  for (const int k : present) {
    summary.columns.push_back(Column("", kMetricLabels[k]));
  }
  summary.columns.push_back(Column("", "Time (s)", "s"));
  summary.Resize();
  for (size_t r = 0; r < scored.size(); ++r) {
    const Bop19Scores& s = scored[r]->result.bop19->scores;
    if (s.average_recall) summary.cells[r][0].value = *s.average_recall;
    for (size_t c = 0; c < present.size(); ++c) {
      if (const Bop19MetricScore* metric = s.Find(kMetricNames[present[c]])) {
        summary.cells[r][c + 1].value = metric->average_recall;
      }
    }
    if (s.time_per_image_s >= 0.0) summary.cells[r].back().value = s.time_per_image_s;
  }
  summary.notes.push_back(
      "AR = mean of AR_VSD, AR_MSSD and AR_MSPD; each AR_x = the mean recall over its "
      "thresholds (docs/metrics.md, \"BOP 2019\"). Time: mean seconds per image of the CSV's "
      "time column (a dash: some row has time -1).");
  if (!any_ar) {
    summary.notes.push_back(
        "No BOP AR: VSD was not computed, and a mean of AR_MSSD and AR_MSPD alone is not the "
        "BOP AR (the dashes in column AR).");
  }

  Table objects;
  objects.id = "bop19_objects";
  objects.title = "BOP Challenge 2019: Average Recall per object";
  std::set<int> obj_ids;
  for (const ReportMethod* m : scored) {
    for (const Bop19MetricScore& metric : m->result.bop19->scores.metrics) {
      for (const auto& [obj_id, ar] : metric.object_average_recall) obj_ids.insert(obj_id);
    }
  }
  // YCB-Video's names for ycbv (and results files that predate Bop19Record::dataset), the
  // model files' obj_NNNNNN for the other BOP datasets.
  std::string dataset = "ycbv";
  for (const ReportMethod* m : scored) {
    const std::string& d = m->result.bop19->dataset;
    if (!d.empty() && d != "ycbv") dataset = d;
  }
  for (const int obj_id : obj_ids) objects.rows.push_back(Bop19ObjectName(obj_id, dataset));
  for (const ReportMethod* m : scored) {
    for (const int k : present) {
      objects.columns.push_back(Column(m->name, kMetricLabels[k]));
    }
  }
  objects.Resize();
  size_t c = 0;
  for (const ReportMethod* m : scored) {
    for (const int k : present) {
      if (const Bop19MetricScore* metric = m->result.bop19->scores.Find(kMetricNames[k])) {
        size_t r = 0;
        for (const int obj_id : obj_ids) {
          const auto it = metric->object_average_recall.find(obj_id);
          if (it != metric->object_average_recall.end()) objects.cells[r][c].value = it->second;
          ++r;
        }
      }
      ++c;
    }
  }
  objects.notes.push_back(
      "Per object: the mean over the thresholds of the object's recall (its matched valid "
      "instances / its valid instances; bop_toolkit score.py obj_recalls). BOP reports no "
      "per-object AR; this is the same recall restricted to one object.");
  return {summary, objects};
}

}  // namespace posebench
