// Readers and builders for the ablation (posebench.ablation/1) and frame-rate
// (posebench.framerates/1) inputs; the formats are documented in docs/reports.md.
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
#include "eval/results.h"
#include "reports/tables/tables.h"

namespace posebench {
namespace {

using nlohmann::json;

json ParseJsonFile(const std::string& path, const char* schema) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  const json root = ReadJsonStrict(in, path);
  const JsonFieldReader r(path);
  if (!root.is_object()) r.Expected("", fmt::format("a {} object", schema), root);
  if (r.String(root, "", "schema") != schema) {
    r.Expected("schema", fmt::format("\"{}\"", schema), root["schema"]);
  }
  return root;
}

std::string PublishedSource(const ReferenceSpec& reference) {
  return reference.data.source == "published" ? std::string(kPublishedCitation)
                                              : reference.data.source;
}

}  // namespace

AblationInput ReadAblationJson(const std::string& path) {
  const json root = ParseJsonFile(path, "posebench.ablation/1");
  const JsonFieldReader r(path);
  AblationInput input;
  input.source = path;
  input.method = r.OptionalString(root, "", "method").value_or("");
  if (input.method.empty()) r.Fail("method", "expected a method label");
  input.published_method = r.OptionalString(root, "", "published_method").value_or("");
  const json& entries = r.Array(root, "", "entries");
  if (entries.empty()) r.Expected("entries", "a non-empty array", entries);
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::set<int> lengths;
  for (size_t i = 0; i < entries.size(); ++i) {
    const json& j = r.AsObject(entries[i], JsonFieldReader::Index("entries", i));
    const std::string field = JsonFieldReader::Index("entries", i);
    AblationEntry e;
    const int64_t length = r.Int(j, field, "video_length", 1);
    if (length > std::numeric_limits<int>::max()) {
      r.Expected(field + ".video_length", "a video length that fits an int", j["video_length"]);
    }
    e.video_length = static_cast<int>(length);
    if (!lengths.insert(e.video_length).second) {
      r.Fail(field + ".video_length",
             fmt::format("a video length used once, {} repeats", e.video_length));
    }
    e.results = r.OptionalString(j, field, "results").value_or("");
    if (!e.results.empty()) {
      // Results paths are relative to the ablation file's folder.
      std::filesystem::path results_path(e.results);
      if (results_path.is_relative()) results_path = base / results_path;
      const ResultsFile results = ReadResultsJson(results_path.string());
      const std::string method_name = r.OptionalString(j, field, "results_method").value_or("");
      const MethodResult* m = nullptr;
      if (!method_name.empty()) {
        m = results.FindMethod(method_name);
      } else if (results.methods.size() == 1) {
        m = &results.methods.front();
      }
      if (m == nullptr) {
        r.Fail(field + ".results_method",
               fmt::format("the name of one method in {} (it has {})", results_path.string(),
                           results.methods.size()));
      }
      const auto all = m->summary.rows.find(kAllObjects);
      if (all == m->summary.rows.end()) {
        throw InputError(results_path.string(), "method '" + m->name + "'", "an ALL row");
      }
      e.add_auc = all->second.add_auc;
      e.adds_auc = all->second.adds_auc;
      e.add_or_adds_auc = all->second.add_or_adds_auc;
    } else {
      e.add_auc = r.NullableNumber(j, field, "add_auc");
      e.adds_auc = r.NullableNumber(j, field, "adds_auc");
      e.add_or_adds_auc = r.NullableNumber(j, field, "add_or_adds_auc");
      if (!e.add_auc && !e.adds_auc && !e.add_or_adds_auc) {
        r.Fail(field, "expected 'results' or at least one of add_auc, adds_auc, add_or_adds_auc");
      }
    }
    input.entries.push_back(std::move(e));
  }
  return input;
}

Table BuildAblationTable(const AblationInput& input, const std::vector<SummaryMetric>& metrics,
                         const std::optional<ReferenceSpec>& reference) {
  Table t;
  t.id = "ablation";
  t.title = "Effect of the video length L (ALL objects), AUC x100";
  t.row_header = "Video length";
  std::string ref_table = "table4";
  if (reference && !reference->table.empty()) ref_table = reference->table;
  std::map<int, std::optional<size_t>> by_length;  // L -> entry index
  for (size_t i = 0; i < input.entries.size(); ++i) by_length[input.entries[i].video_length] = i;
  const std::string published_method =
      input.published_method.empty() ? input.method : input.published_method;
  std::map<int, const PublishedRow*> published;
  if (reference) {
    const std::string prefix = published_method + " L=";
    for (const PublishedRow& r : reference->data.rows) {
      if (r.table != ref_table || r.object != kAllObjects || r.method.rfind(prefix, 0) != 0) {
        continue;
      }
      try {
        const int length = std::stoi(r.method.substr(prefix.size()));
        published[length] = &r;
        by_length.try_emplace(length);
      } catch (const std::exception&) {
        continue;  // not a "L=<n>" method of this ablation
      }
    }
  }
  for (const auto& [length, index] : by_length) t.rows.push_back(fmt::format("L={}", length));
  for (SummaryMetric metric : metrics) {
    TableColumn c;
    c.method = input.method;
    c.metric = SummaryMetricLabel(metric);
    t.columns.push_back(c);
  }
  if (reference) {
    for (SummaryMetric metric : metrics) {
      TableColumn c;
      c.method = published_method + " (published)";
      c.metric = SummaryMetricLabel(metric);
      c.published = true;
      t.columns.push_back(c);
    }
  }
  t.Resize();
  size_t r = 0;
  const bool mixed = TableAddIsAddOrAdds(ref_table);
  for (const auto& [length, index] : by_length) {
    for (size_t k = 0; k < metrics.size(); ++k) {
      if (index) {
        const AblationEntry& e = input.entries[*index];
        // Shares are not part of an ablation entry: not available.
        t.cells[r][k].value = metrics[k] == SummaryMetric::kAddAuc         ? e.add_auc
                              : metrics[k] == SummaryMetric::kAddsAuc      ? e.adds_auc
                              : metrics[k] == SummaryMetric::kAddOrAddsAuc ? e.add_or_adds_auc
                                                                           : std::nullopt;
      }
      const auto p = published.find(length);
      if (reference && p != published.end()) {
        std::optional<double> v;
        if (metrics[k] == SummaryMetric::kAddsAuc) v = p->second->adds_auc;
        if (metrics[k] == SummaryMetric::kAddOrAddsAuc && mixed) v = p->second->add_auc;
        if (metrics[k] == SummaryMetric::kAddAuc && !mixed) v = p->second->add_auc;
        t.cells[r][metrics.size() + k].value = v;
      }
    }
    ++r;
  }
  MarkBestPerColumn(t);
  t.notes.push_back("Bold: best video length of each column; \xE2\x80\x93: not available.");
  t.notes.push_back("Measured: " + input.source + ".");
  if (reference) {
    t.notes.push_back(fmt::format("Published: {} rows \"{} L=<n>\" of {}{}.", ref_table,
                                  published_method, PublishedSource(*reference),
                                  mixed ? " (its ADD column is read as ADD(-S))" : ""));
  }
  return t;
}

FramerateInput ReadFrameratesJson(const std::string& path) {
  const json root = ParseJsonFile(path, "posebench.framerates/1");
  const JsonFieldReader r(path);
  FramerateInput input;
  input.source = path;
  input.machine = r.OptionalString(root, "", "machine").value_or("");
  if (input.machine.empty()) r.Fail("machine", "expected a description of the machine measured");
  const json& rates = r.Array(root, "", "rates");
  for (size_t i = 0; i < rates.size(); ++i) {
    const std::string field = JsonFieldReader::Index("rates", i);
    const json& j = r.AsObject(rates[i], field);
    FramerateEntry e;
    e.method = r.OptionalString(j, field, "method").value_or("");
    if (e.method.empty()) r.Fail(field + ".method", "expected a name");
    e.published_method = r.OptionalString(j, field, "published_method").value_or("");
    const std::optional<double> fps = r.NullableNumber(j, field, "fps");
    const std::optional<double> frames = r.NullableNumber(j, field, "frames");
    e.seconds = r.NullableNumber(j, field, "seconds");
    if (frames) e.frames = static_cast<int64_t>(*frames);
    if (fps) {
      e.fps = *fps;
    } else if (frames && e.seconds && *e.seconds > 0.0 && *frames > 0.0) {
      e.fps = *frames / *e.seconds;
    } else {
      r.Fail(field, "expected 'fps', or 'frames' and 'seconds' (both positive)");
    }
    if (!(e.fps > 0.0) || !std::isfinite(e.fps)) {
      r.Fail(field + ".fps", fmt::format("expected a positive number, got {}", e.fps));
    }
    input.rates.push_back(std::move(e));
  }
  return input;
}

Table BuildFramerateTable(const FramerateInput& input,
                          const std::optional<ReferenceSpec>& reference) {
  Table t;
  t.id = "framerate";
  t.title = "Frame rates (frames per second)";
  t.row_header = "Method";
  const std::string ref_table =
      reference && !reference->table.empty() ? reference->table : "table3";
  TableColumn measured;
  measured.method = "Measured";
  measured.metric = "fps";
  t.columns.push_back(measured);
  if (reference) {
    TableColumn pub = measured;
    pub.method = "Published";
    pub.published = true;
    t.columns.push_back(pub);
  }
  std::vector<std::pair<std::optional<double>, std::optional<double>>> values;
  std::set<std::string> used;
  for (const FramerateEntry& e : input.rates) {
    const std::string pub_name = e.published_method.empty() ? e.method : e.published_method;
    std::optional<double> pub;
    if (reference) {
      if (const PublishedRow* row = reference->data.Find(ref_table, pub_name, "fps")) {
        pub = row->add_auc;
        used.insert(pub_name);
      }
    }
    t.rows.push_back(pub_name == e.method ? e.method : e.method + " (" + pub_name + ")");
    values.emplace_back(e.fps, pub);
  }
  if (reference) {
    for (const std::string& name : reference->data.Methods(ref_table)) {
      if (used.count(name) > 0) continue;
      const PublishedRow* row = reference->data.Find(ref_table, name, "fps");
      if (row == nullptr) continue;
      t.rows.push_back(name);
      values.emplace_back(std::nullopt, row->add_auc);
    }
  }
  t.Resize();
  for (size_t r = 0; r < t.rows.size(); ++r) {
    t.cells[r][0].value = values[r].first;
    if (reference) t.cells[r][1].value = values[r].second;
  }
  MarkBestPerColumn(t);
  t.notes.push_back("Measured on: " + input.machine + " (" + input.source + ").");
  if (reference) {
    t.notes.push_back(fmt::format("Published: {} of {}{}.", ref_table, PublishedSource(*reference),
                                  reference->data.source == "published"
                                      ? "; its VideoPose rates were measured on a GeForce GTX "
                                        "1080 Ti"
                                      : ""));
  }
  t.notes.push_back(
      "Bold: fastest of each column; rates from different machines are not "
      "directly comparable.");
  return t;
}

}  // namespace posebench
