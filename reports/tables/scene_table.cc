// BuildSceneTable: the per-scene (sequence) breakdown (reports/tables/tables.h).
#include <set>

#include <fmt/format.h>

#include "reports/tables/reference_values.h"
#include "reports/tables/table_intervals.h"
#include "reports/tables/tables.h"

namespace posebench {

Table BuildSceneTable(const MethodSet& methods, const std::vector<SummaryMetric>& metrics,
                      int min_instances) {
  Table t;
  t.id = "scenes";
  t.row_header = "Scene";
  bool any_share = false;
  for (SummaryMetric m : metrics) any_share = any_share || !IsAucMetric(m);
  t.title = fmt::format("Pose accuracy per scene (its objects pooled): {}, x100{}",
                        reports_internal::AucConvention(methods), any_share ? "; shares in %" : "");
  // Each method's per-scene rows from its instances, with its file's options and the set's
  // symmetric set (so a --symmetric preset applies here too).
  std::vector<std::map<int, SummaryRows>> scenes(methods.methods().size());
  std::set<int> all_scenes;
  for (size_t i = 0; i < methods.methods().size(); ++i) {
    const ReportMethod& m = methods.methods()[i];
    SummaryOptions options = m.file->options;
    options.symmetric = methods.symmetric();
    options.by_scene = true;
    // Only the by-scene rows are used, and they carry no intervals: no bootstrap of the file's
    // object rows (ALL's interval comes from the results file's own summary).
    options.bootstrap.resamples = 0;
    scenes[i] = Summarize(m.result.instances, options).by_scene;
    for (const auto& [scene, rows] : scenes[i]) all_scenes.insert(scene);
  }
  for (int scene : all_scenes) t.rows.push_back(fmt::format("{:04d}", scene));
  t.rows.emplace_back(kAllObjects);
  for (const ReportMethod& m : methods.methods()) {
    for (SummaryMetric metric : metrics) {
      TableColumn c;
      c.method = m.name;
      c.metric = std::string(SummaryMetricLabel(metric)) + (IsAucMetric(metric) ? "" : " %");
      t.columns.push_back(c);
    }
  }
  t.Resize();
  const auto row_of = [&](size_t method, size_t r) -> const SummaryRow* {
    const SummaryRows* rows = nullptr;
    if (r + 1 == t.rows.size()) {
      rows = &methods.methods()[method].result.summary.rows;
    } else {
      const auto it = scenes[method].find(std::stoi(t.rows[r]));
      if (it == scenes[method].end()) return nullptr;
      rows = &it->second;
    }
    const auto all = rows->find(kAllObjects);
    return all == rows->end() || all->second.n == 0 ? nullptr : &all->second;
  };
  for (size_t r = 0; r < t.rows.size(); ++r) {
    for (size_t i = 0; i < methods.methods().size(); ++i) {
      const SummaryRow* row = row_of(i, r);
      if (row == nullptr) continue;
      for (size_t k = 0; k < metrics.size(); ++k) {
        std::optional<double> v = SummaryMetricValue(*row, metrics[k]);
        if (v && !IsAucMetric(metrics[k])) *v *= 100.0;
        t.cells[r][i * metrics.size() + k].value = v;
        // Only ALL has intervals: by-scene rows are summarised here without a bootstrap.
        if (v)
          t.cells[r][i * metrics.size() + k].interval =
              reports_internal::CellInterval(*row, metrics[k]);
      }
    }
  }
  MarkBestPerRow(t);
  t.interval_note = reports_internal::IntervalNote(methods);
  t.notes.push_back(
      "Each scene row pools every instance of the scene; ALL is the results file's pooled row. "
      "Bold/underlined: best of the row; \xE2\x80\x93: no instances.");
  reports_internal::FlagFewInstances(t, min_instances,
                                     [&](size_t r, size_t c) -> std::optional<int64_t> {
                                       const size_t method = c / metrics.size();
                                       if (!IsAucMetric(metrics[c % metrics.size()])) {
                                         return std::nullopt;
                                       }
                                       const SummaryRow* row = row_of(method, r);
                                       if (row == nullptr) return std::nullopt;
                                       return row->n;
                                     });
  if (HasAddOrAdds(metrics))
    t.notes.push_back(reports_internal::SymmetricNote(methods.symmetric()));
  reports_internal::AddConventionNotes(methods, false, t);
  return t;
}

}  // namespace posebench
