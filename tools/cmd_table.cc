// posebench table: paper-style tables from results files (docs/reports.md). Never re-evaluates:
// every number comes from the results files (or, with --symmetric, is re-summarised from their
// per-instance errors).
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

struct TableArgs {
  std::vector<std::string> results;
  std::string methods;
  std::string metric;
  std::string symmetric;
  std::vector<std::string> groups;
  std::string reference;
  std::string format = "md";
  std::string out;
  std::string kind = "objects";
  std::string ablation;
  std::string framerates;
  bool latex_fragment = false;
};

void Emit(const std::vector<Table>& tables, const TableArgs& args) {
  const TableFormat format = ParseTableFormat(args.format);
  if (args.out.empty()) {
    WriteTables(tables, format, std::cout, !args.latex_fragment);
  } else {
    WriteFileAtomically(args.out, [&](std::ostream& out) {
      WriteTables(tables, format, out, !args.latex_fragment);
    });
  }
}

int RunTable(const TableArgs& args) {
  const TableFormat format = ParseTableFormat(args.format);  // fail early on a bad format
  (void)format;
  std::optional<ReferenceSpec> reference;
  if (!args.reference.empty()) reference = ParseReferenceSpec(args.reference);
  if (args.kind == "ablation") {
    if (args.ablation.empty())
      throw UsageError("table --kind ablation: --ablation FILE is required");
    const std::vector<TableMetric> metrics =
        ParseTableMetrics(args.metric.empty() ? "ad-s,adds" : args.metric);
    Emit({BuildAblationTable(ReadAblationJson(args.ablation), metrics, reference)}, args);
    return 0;
  }
  if (args.kind == "framerate") {
    if (args.framerates.empty()) {
      throw UsageError("table --kind framerate: --framerates FILE is required");
    }
    Emit({BuildFramerateTable(ReadFrameratesJson(args.framerates), reference)}, args);
    return 0;
  }
  if (args.kind != "objects" && args.kind != "stats") {
    throw UsageError(fmt::format(
        "--kind: unknown kind '{}' (expected objects, stats, ablation or framerate)", args.kind));
  }
  MethodSetOptions set_options;
  set_options.results_paths = args.results;
  set_options.methods = SplitCommaList(args.methods);
  set_options.symmetric = args.symmetric;
  const MethodSet methods = MethodSet::Load(set_options);
  if (args.kind == "stats") {
    Emit(BuildStatsTables(methods), args);
    return 0;
  }
  ObjectsTableOptions options;
  options.metrics = ParseTableMetrics(args.metric.empty() ? "add,adds" : args.metric);
  for (const std::string& g : args.groups) options.groups.push_back(ParseMethodGroup(g));
  options.reference = reference;
  Emit({BuildObjectsTable(methods, options)}, args);
  return 0;
}

}  // namespace

Command TableCommand() {
  return {"table", "paper-style tables (objects, stats, ablation, framerate) from results files",
          [](CLI::App& app) -> RunFunction {
            auto args = std::make_shared<TableArgs>();
            app.add_option("--results", args->results,
                           "results files (posebench.results/1), repeatable; PATH, NAME=PATH or "
                           "PATH:OLD=NEW[,OLD2=NEW2] renames methods on load");
            app.add_option("--kind", args->kind,
                           "objects (Tables 1/2, default), stats, ablation (Table 4), "
                           "framerate (Table 3)");
            app.add_option("--methods", args->methods,
                           "comma-separated method names and their column order (default: all)");
            app.add_option("--metric", args->metric,
                           "add,adds (default) or ad-s for ADD(-S); any comma-separated mix");
            app.add_option("--symmetric", args->symmetric,
                           "re-summarise ADD(-S) with this preset (none, densefusion, bop) or "
                           "list of objects");
            app.add_option("--group", args->groups,
                           "\"GROUP=NAME,NAME\": a method group (repeatable); bold marks the "
                           "best within a group");
            app.add_option("--reference", args->reference,
                           "published[:table1|table2] or FILE[:TABLE]: published columns beside "
                           "the measured ones");
            app.add_option("--ablation", args->ablation,
                           "posebench.ablation/1 file (--kind ablation)");
            app.add_option("--framerates", args->framerates,
                           "posebench.framerates/1 file (--kind framerate)");
            app.add_option("--format", args->format, "md (default), latex, csv, json or html");
            app.add_flag("--latex-fragment", args->latex_fragment,
                         "LaTeX: only the table environment, no document around it");
            app.add_option("--out", args->out, "output file (default: standard output)");
            return [args] {
              if (args->results.empty() && args->kind != "ablation" && args->kind != "framerate") {
                throw UsageError("table: --results FILE is required");
              }
              return RunTable(*args);
            };
          }};
}

}  // namespace posebench::cli
