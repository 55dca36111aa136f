// posebench compare: per object, measured minus published (docs/reports.md).
#include <iostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "reports/method_set.h"
#include "reports/table_writers.h"
#include "reports/tables.h"
#include "tools/command.h"

namespace posebench::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> results;
  std::string reference = "published";
  std::vector<std::string> mappings;
  std::string metric;
  std::string symmetric;
  std::string format = "md";
  std::string out;
};

int RunCompare(const CompareArgs& args) {
  const TableFormat format = ParseTableFormat(args.format);
  MethodSetOptions set_options;
  set_options.results_paths = args.results;
  set_options.symmetric = args.symmetric;
  const MethodSet methods = MethodSet::Load(set_options);
  const ReferenceSpec reference = ParseReferenceSpec(args.reference);
  MethodMapping mapping;
  for (const std::string& m : args.mappings) {
    const size_t eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
      throw UsageError(fmt::format("--method: expected NAME=PUBLISHED_NAME, got '{}'", m));
    }
    mapping.emplace_back(m.substr(0, eq), m.substr(eq + 1));
  }
  const std::vector<TableMetric> metrics =
      ParseTableMetrics(args.metric.empty() ? "add,adds" : args.metric);
  const std::vector<Table> tables = {BuildCompareTable(methods, reference, mapping, metrics)};
  if (args.out.empty()) {
    WriteTables(tables, format, std::cout);
  } else {
    WriteFileAtomically(args.out, [&](std::ostream& out) { WriteTables(tables, format, out); });
  }
  return 0;
}

}  // namespace

Command CompareCommand() {
  return {"compare", "per object, measured minus published AUCs", [](CLI::App& app) -> RunFunction {
            auto args = std::make_shared<CompareArgs>();
            app.add_option("--results", args->results,
                           "results files (posebench.results/1), repeatable; PATH, NAME=PATH or "
                           "PATH:OLD=NEW[,OLD2=NEW2] renames methods on load")
                ->required();
            app.add_option("--reference", args->reference,
                           "published[:table1|table2] (default published) or FILE[:TABLE]");
            app.add_option("--method", args->mappings,
                           "NAME=PUBLISHED_NAME (repeatable); default: methods whose name the "
                           "published table has");
            app.add_option("--metric", args->metric, "add,adds (default) or ad-s");
            app.add_option("--symmetric", args->symmetric,
                           "re-summarise ADD(-S) with this preset or list of objects");
            app.add_option("--format", args->format, "md (default), latex, csv, json or html");
            app.add_option("--out", args->out, "output file (default: standard output)");
            return [args] { return RunCompare(*args); };
          }};
}

}  // namespace posebench::cli
