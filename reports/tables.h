// Table builders: the paper's forms computed from results files (never re-evaluating).
//   objects   - Tables 1/2: per-object AUCs, one column group per method (BuildObjectsTable)
//   compare   - measured minus published per object (BuildCompareTable)
//   stats     - per-object counts and < 2 cm shares, and per-method events (BuildStatsTables)
//   ablation  - Table 4: video length L against ALL (BuildAblationTable)
//   framerate - Table 3: measured frame rates beside the published ones (BuildFramerateTable)
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reports/method_set.h"
#include "reports/published.h"
#include "reports/table.h"

namespace posebench {

enum class TableMetric { kAdd, kAdds, kAddOrAdds };
const char* TableMetricLabel(TableMetric metric);  // "ADD", "ADD-S", "ADD(-S)"
// "add,adds" (default), "ad-s" / "add(-s)" / "add-or-adds", "adds" / "add-s", in any
// comma-separated combination; UsageError otherwise.
std::vector<TableMetric> ParseTableMetrics(const std::string& text);
bool HasAddOrAdds(const std::vector<TableMetric>& metrics);

// --group "Video=NAME,NAME": a named group of methods (measured or published names).
struct MethodGroup {
  std::string name;
  std::vector<std::string> methods;
};
MethodGroup ParseMethodGroup(const std::string& text);  // UsageError when malformed

// The published table a reference uses: the one named, else table2 for ADD(-S), else table1.
std::string ReferenceTable(const ReferenceSpec& reference, const std::vector<TableMetric>& metrics);

struct ObjectsTableOptions {
  std::vector<TableMetric> metrics = {TableMetric::kAdd, TableMetric::kAdds};
  std::vector<MethodGroup> groups;
  std::optional<ReferenceSpec> reference;
};
Table BuildObjectsTable(const MethodSet& methods, const ObjectsTableOptions& options);

// measured method name -> published method name.
using MethodMapping = std::vector<std::pair<std::string, std::string>>;
// Without `mapping`, every measured method whose name the reference table has.
Table BuildCompareTable(const MethodSet& methods, const ReferenceSpec& reference,
                        const MethodMapping& mapping, const std::vector<TableMetric>& metrics);

// "stats": n, misses, invalid, ADD < 2 cm, ADD-S < 2 cm (%) per object and method;
// "events": estimates, duplicates, ignored, invalid estimates, missing frames per method.
std::vector<Table> BuildStatsTables(const MethodSet& methods);

// posebench.ablation/1 (docs/reports.md).
struct AblationEntry {
  int video_length = 0;
  std::optional<double> add_auc, adds_auc, add_or_adds_auc;  // ALL, x100
  std::string results;                                       // when read from a results file
};
struct AblationInput {
  std::string source;
  std::string method;            // label of the measured column
  std::string published_method;  // prefix of table4 methods ("<name> L=<n>")
  std::vector<AblationEntry> entries;
};
AblationInput ReadAblationJson(const std::string& path);
Table BuildAblationTable(const AblationInput& input, const std::vector<TableMetric>& metrics,
                         const std::optional<ReferenceSpec>& reference);

// posebench.framerates/1 (docs/reports.md).
struct FramerateEntry {
  std::string method;
  std::string published_method;  // empty: same as method
  double fps = 0.0;
  std::optional<int64_t> frames;
  std::optional<double> seconds;
};
struct FramerateInput {
  std::string source;
  std::string machine;
  std::vector<FramerateEntry> rates;
};
FramerateInput ReadFrameratesJson(const std::string& path);
Table BuildFramerateTable(const FramerateInput& input,
                          const std::optional<ReferenceSpec>& reference);

}  // namespace posebench
