#include "reports/tables.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"

namespace posebench {
namespace {

std::optional<double> MeasuredValue(const MethodResult& m, const std::string& object,
                                    TableMetric metric) {
  const auto it = m.summary.rows.find(object);
  if (it == m.summary.rows.end() || it->second.n == 0) return std::nullopt;
  switch (metric) {
    case TableMetric::kAdd:
      return it->second.add_auc;
    case TableMetric::kAdds:
      return it->second.adds_auc;
    case TableMetric::kAddOrAdds:
      return it->second.add_or_adds_auc;
  }
  return std::nullopt;
}

// A published value for `metric`; table1-style tables derive ADD(-S) per object from the
// symmetric set (not for ALL, which pools instances and cannot be derived).
std::optional<double> PublishedValue(const PublishedData& data, const std::string& table,
                                     const std::string& method, const std::string& object,
                                     TableMetric metric, const SymmetricSet& symmetric) {
  const PublishedRow* row = data.Find(table, method, object);
  if (row == nullptr) return std::nullopt;
  const bool add_is_mixed = TableAddIsAddOrAdds(table);
  switch (metric) {
    case TableMetric::kAdd:
      if (add_is_mixed) return std::nullopt;
      return row->add_auc;
    case TableMetric::kAdds:
      return row->adds_auc;
    case TableMetric::kAddOrAdds:
      if (add_is_mixed) return row->add_auc;
      if (object == "ALL") return std::nullopt;
      return symmetric.Contains(object) ? row->adds_auc : std::optional<double>(row->add_auc);
  }
  return std::nullopt;
}

std::string GroupOf(const std::vector<MethodGroup>& groups, const std::string& name) {
  for (const MethodGroup& g : groups) {
    if (std::find(g.methods.begin(), g.methods.end(), name) != g.methods.end()) return g.name;
  }
  return "";
}

std::string TableTitle(const std::string& table) {
  if (table.size() > 5 && table.compare(0, 5, "table") == 0) return "Table " + table.substr(5);
  return table;
}

std::string SymmetricNote(const SymmetricSet& symmetric) {
  std::string objects;
  for (const std::string& o : symmetric.objects) objects += (objects.empty() ? "" : ", ") + o;
  return fmt::format("ADD(-S) uses ADD-S for the symmetric set '{}': {}.", symmetric.name,
                     objects.empty() ? "no object" : objects);
}

}  // namespace

const char* TableMetricLabel(TableMetric metric) {
  switch (metric) {
    case TableMetric::kAdd:
      return "ADD";
    case TableMetric::kAdds:
      return "ADD-S";
    case TableMetric::kAddOrAdds:
      return "ADD(-S)";
  }
  return "?";
}

std::vector<TableMetric> ParseTableMetrics(const std::string& text) {
  std::vector<TableMetric> metrics;
  for (const std::string& name : SplitCommaList(text)) {
    std::string lower;
    for (char ch : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    TableMetric m;
    if (lower == "add") {
      m = TableMetric::kAdd;
    } else if (lower == "adds" || lower == "add-s") {
      m = TableMetric::kAdds;
    } else if (lower == "ad-s" || lower == "add(-s)" || lower == "add-or-adds" ||
               lower == "add_or_adds") {
      m = TableMetric::kAddOrAdds;
    } else {
      throw UsageError(fmt::format(
          "--metric: unknown metric '{}' (expected add, adds or ad-s, comma-separated)", name));
    }
    if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
  }
  if (metrics.empty()) throw UsageError("--metric: expected at least one of add, adds, ad-s");
  return metrics;
}

bool HasAddOrAdds(const std::vector<TableMetric>& metrics) {
  return std::find(metrics.begin(), metrics.end(), TableMetric::kAddOrAdds) != metrics.end();
}

MethodGroup ParseMethodGroup(const std::string& text) {
  const size_t eq = text.find('=');
  MethodGroup group;
  if (eq != std::string::npos) {
    group.name = std::string(Trim(std::string_view(text).substr(0, eq)));
    group.methods = SplitCommaList(text.substr(eq + 1));
  }
  if (group.name.empty() || group.methods.empty()) {
    throw UsageError(
        fmt::format("--group: expected \"GROUP=METHOD,METHOD,...\", got \"{}\"", text));
  }
  return group;
}

std::string ReferenceTable(const ReferenceSpec& reference,
                           const std::vector<TableMetric>& metrics) {
  if (!reference.table.empty()) return reference.table;
  return HasAddOrAdds(metrics) ? "table2" : "table1";
}

Table BuildObjectsTable(const MethodSet& methods, const ObjectsTableOptions& options) {
  Table t;
  t.id = "objects";
  t.title = "Pose accuracy per object: AUC of the accuracy-threshold curve (max 0.1 m), x100";
  t.rows = methods.RowObjects();
  // Columns: measured methods, then published ones; grouped columns follow the groups' order.
  struct Source {
    std::string label, name, group;
    const ReportMethod* measured = nullptr;
  };
  std::vector<Source> sources;
  for (const ReportMethod& m : methods.methods()) {
    sources.push_back({m.name, m.name, GroupOf(options.groups, m.name), &m});
  }
  std::string ref_table;
  if (options.reference) {
    ref_table = ReferenceTable(*options.reference, options.metrics);
    if (!options.reference->data.HasTable(ref_table)) {
      throw UsageError(fmt::format("--reference: {} has no table '{}'",
                                   options.reference->data.source, ref_table));
    }
    for (const std::string& name : options.reference->data.Methods(ref_table)) {
      std::string group = GroupOf(options.groups, name);
      if (group.empty()) group = GroupOf(options.groups, name + " (published)");
      sources.push_back({name + " (published)", name, group.empty() ? "Published" : group});
    }
  }
  bool any_group = false;
  for (const Source& s : sources) any_group = any_group || !s.group.empty();
  for (Source& s : sources) {
    if (any_group && s.group.empty()) s.group = "Measured";
  }
  for (const MethodGroup& g : options.groups) {
    bool used = false;
    for (const Source& s : sources) used = used || s.group == g.name;
    if (!used) {
      throw UsageError(fmt::format("--group {}: none of its methods is in the table", g.name));
    }
  }
  if (!options.groups.empty()) {
    std::vector<std::string> order;
    for (const MethodGroup& g : options.groups) order.push_back(g.name);
    order.push_back("Measured");
    order.push_back("Published");
    std::stable_sort(sources.begin(), sources.end(), [&](const Source& a, const Source& b) {
      return std::find(order.begin(), order.end(), a.group) <
             std::find(order.begin(), order.end(), b.group);
    });
  }
  for (const Source& s : sources) {
    for (TableMetric metric : options.metrics) {
      TableColumn c;
      c.group = s.group;
      c.method = s.label;
      c.metric = TableMetricLabel(metric);
      c.published = s.measured == nullptr;
      t.columns.push_back(c);
    }
  }
  t.Resize();
  for (size_t r = 0; r < t.rows.size(); ++r) {
    size_t c = 0;
    for (const Source& s : sources) {
      for (TableMetric metric : options.metrics) {
        t.cells[r][c++].value = s.measured != nullptr
                                    ? MeasuredValue(s.measured->result, t.rows[r], metric)
                                    : PublishedValue(options.reference->data, ref_table, s.name,
                                                     t.rows[r], metric, methods.symmetric());
      }
    }
  }
  MarkBestPerRow(t);
  t.notes.push_back(
      "Bold: best of the row within a group; underlined: best of the row over all columns "
      "(ties all marked); \xE2\x80\x93: no instances of that object.");
  if (HasAddOrAdds(options.metrics)) t.notes.push_back(SymmetricNote(methods.symmetric()));
  if (options.reference) {
    t.notes.push_back(fmt::format(
        "Published columns: {} of {}{}.", TableTitle(ref_table),
        options.reference->data.source == "published" ? std::string(kPublishedCitation)
                                                      : options.reference->data.source,
        TableAddIsAddOrAdds(ref_table) ? " (its ADD column is ADD(-S), as printed)" : ""));
  }
  return t;
}

Table BuildCompareTable(const MethodSet& methods, const ReferenceSpec& reference,
                        const MethodMapping& mapping, const std::vector<TableMetric>& metrics) {
  const std::string ref_table = ReferenceTable(reference, metrics);
  if (!reference.data.HasTable(ref_table)) {
    throw UsageError(
        fmt::format("--reference: {} has no table '{}'", reference.data.source, ref_table));
  }
  const std::vector<std::string> published = reference.data.Methods(ref_table);
  std::string published_list;
  for (const std::string& p : published) published_list += (published_list.empty() ? "" : ", ") + p;
  MethodMapping pairs = mapping;
  if (pairs.empty()) {
    for (const ReportMethod& m : methods.methods()) {
      if (std::find(published.begin(), published.end(), m.name) != published.end()) {
        pairs.emplace_back(m.name, m.name);
      }
    }
    if (pairs.empty()) {
      throw UsageError(
          fmt::format("compare: no measured method has a published name; map one with --method "
                      "NAME=PUBLISHED (published methods in {}: {})",
                      ref_table, published_list));
    }
  }
  for (const auto& [measured, pub] : pairs) {
    if (methods.Find(measured) == nullptr) {
      throw UsageError(
          fmt::format("--method {}={}: no measured method '{}'", measured, pub, measured));
    }
    if (std::find(published.begin(), published.end(), pub) == published.end()) {
      throw UsageError(fmt::format("--method {}={}: no published method '{}' in {} (methods: {})",
                                   measured, pub, pub, ref_table, published_list));
    }
  }
  Table t;
  t.id = "compare";
  t.title = fmt::format("Measured minus published ({}), AUC x100", TableTitle(ref_table));
  t.rows = methods.RowObjects();
  for (const auto& [measured, pub] : pairs) {
    for (TableMetric metric : metrics) {
      const std::string label = TableMetricLabel(metric);
      TableColumn c;
      c.method = measured + " vs " + pub;
      c.metric = label;
      t.columns.push_back(c);
      c.metric = label + " published";
      c.published = true;
      t.columns.push_back(c);
      c.metric = label + " \xCE\x94";  // Δ
      c.published = false;
      c.show_sign = true;
      t.columns.push_back(c);
    }
  }
  t.Resize();
  size_t c = 0;
  for (const auto& [measured, pub] : pairs) {
    const ReportMethod* m = methods.Find(measured);
    for (TableMetric metric : metrics) {
      double sum_abs = 0.0;
      int count = 0;
      for (size_t r = 0; r < t.rows.size(); ++r) {
        const std::optional<double> mv = MeasuredValue(m->result, t.rows[r], metric);
        const std::optional<double> pv =
            PublishedValue(reference.data, ref_table, pub, t.rows[r], metric, methods.symmetric());
        t.cells[r][c].value = mv;
        t.cells[r][c + 1].value = pv;
        if (mv && pv) {
          t.cells[r][c + 2].value = *mv - *pv;
          if (t.rows[r] != kAllObjects) {
            sum_abs += std::abs(*mv - *pv);
            ++count;
          }
        }
      }
      if (count > 0) {
        t.notes.push_back(fmt::format("{} vs {} ({}): mean |\xCE\x94| over {} objects = {:.1f}",
                                      measured, pub, TableMetricLabel(metric), count,
                                      sum_abs / count));
      }
      c += 3;
    }
  }
  t.notes.push_back(fmt::format(
      "Published: {} of {}. \xCE\x94 = measured - published; \xE2\x80\x93: not available.",
      TableTitle(ref_table),
      reference.data.source == "published" ? std::string(kPublishedCitation)
                                           : reference.data.source));
  if (HasAddOrAdds(metrics)) t.notes.push_back(SymmetricNote(methods.symmetric()));
  return t;
}

std::vector<Table> BuildStatsTables(const MethodSet& methods) {
  Table t;
  t.id = "stats";
  t.title = "Per-object instance statistics";
  t.rows = methods.RowObjects();
  const char* metrics[] = {"n", "misses", "invalid", "ADD < 2 cm %", "ADD-S < 2 cm %"};
  for (const ReportMethod& m : methods.methods()) {
    for (int k = 0; k < 5; ++k) {
      TableColumn c;
      c.method = m.name;
      c.metric = metrics[k];
      c.decimals = k < 3 ? 0 : 1;
      t.columns.push_back(c);
    }
  }
  t.Resize();
  for (size_t r = 0; r < t.rows.size(); ++r) {
    for (size_t i = 0; i < methods.methods().size(); ++i) {
      const auto& rows = methods.methods()[i].result.summary.rows;
      const auto it = rows.find(t.rows[r]);
      if (it == rows.end() || it->second.n == 0) continue;
      const SummaryRow& s = it->second;
      const double values[] = {static_cast<double>(s.n), static_cast<double>(s.misses),
                               static_cast<double>(s.invalid), 100.0 * s.add_lt_2cm,
                               100.0 * s.adds_lt_2cm};
      for (size_t k = 0; k < 5; ++k) t.cells[r][5 * i + k].value = values[k];
    }
  }
  t.notes.push_back(
      "n: ground-truth instances; misses: no estimate; invalid: unusable estimate (both count as "
      "failures); < 2 cm: share of all n instances.");

  Table e;
  e.id = "events";
  e.title = "Per-method events";
  e.row_header = "Method";
  const char* events[] = {"estimates", "duplicates", "ignored", "invalid estimates",
                          "missing frames"};
  for (const char* name : events) {
    TableColumn c;
    c.metric = name;
    c.decimals = 0;
    e.columns.push_back(c);
  }
  for (const ReportMethod& m : methods.methods()) e.rows.push_back(m.name);
  e.Resize();
  for (size_t r = 0; r < e.rows.size(); ++r) {
    const MethodEvents& ev = methods.methods()[r].result.events;
    const int64_t values[] = {ev.estimates, ev.duplicates, ev.ignored_estimates,
                              ev.invalid_estimates, ev.missing_frames};
    for (size_t k = 0; k < 5; ++k) e.cells[r][k].value = static_cast<double>(values[k]);
  }
  e.notes.push_back(
      "duplicates: estimates dropped by the duplicate policy; ignored: estimates of classes "
      "absent from the frame's ground truth; missing frames: frames without a result file.");
  return {t, e};
}

}  // namespace posebench
