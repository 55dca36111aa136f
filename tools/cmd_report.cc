// posebench report: one self-contained HTML page with tables, plots and provenance
// (docs/reports.md).
#include <iostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "reports/html_report.h"
#include "reports/method_set.h"
#include "tools/command.h"

namespace posebench::cli {
namespace {

struct ReportArgs {
  std::vector<std::string> results;
  std::string out;
  std::string methods;
  std::string metric = "add,adds,ad-s";
  std::string symmetric;
  std::vector<std::string> groups;
  std::string reference;
  std::string title = "posebench report";
  double projection_max_px = 50.0;
  bool no_per_object = false;
};

int RunReport(const ReportArgs& args) {
  MethodSetOptions set_options;
  set_options.results_paths = args.results;
  set_options.methods = SplitCommaList(args.methods);
  set_options.symmetric = args.symmetric;
  const MethodSet methods = MethodSet::Load(set_options);
  ReportOptions options;
  options.title = args.title;
  options.metrics = ParseTableMetrics(args.metric);
  for (const std::string& g : args.groups) options.groups.push_back(ParseMethodGroup(g));
  if (!args.reference.empty()) options.reference = ParseReferenceSpec(args.reference);
  if (!(args.projection_max_px > 0)) throw UsageError("--proj-max must be positive");
  options.plot.projection_max_px = args.projection_max_px;
  options.per_object_plots = !args.no_per_object;
  options.generated = UtcNowIso8601();
  const std::string path = args.out + "/report.html";
  WriteFileAtomically(path, [&](std::ostream& out) { WriteHtmlReport(methods, options, out); });
  std::cerr << "posebench report: wrote " << path << "\n";
  return 0;
}

}  // namespace

Command ReportCommand() {
  return {"report", "one self-contained HTML page: tables, plots and provenance",
          [](CLI::App& app) -> RunFunction {
            auto args = std::make_shared<ReportArgs>();
            app.add_option("--results", args->results,
                           "results files (posebench.results/1), repeatable; PATH, NAME=PATH or "
                           "PATH:OLD=NEW[,OLD2=NEW2] renames methods on load")
                ->required();
            app.add_option("--out", args->out, "output folder (writes report.html)")->required();
            app.add_option("--methods", args->methods,
                           "comma-separated method names (default: all)");
            app.add_option("--metric", args->metric, "table metrics (default add,adds,ad-s)");
            app.add_option("--symmetric", args->symmetric,
                           "re-summarise ADD(-S) with this preset or list of objects");
            app.add_option("--group", args->groups, "\"GROUP=NAME,NAME\" (repeatable)");
            app.add_option("--reference", args->reference,
                           "published[:table1|table2] or FILE[:TABLE] columns in the table");
            app.add_option("--title", args->title, "page title");
            app.add_option("--proj-max", args->projection_max_px,
                           "projection error axis maximum in pixels (default 50)");
            app.add_flag("--no-per-object-plots", args->no_per_object,
                         "only the ALL curves (smaller page)");
            return [args] { return RunReport(*args); };
          }};
}

}  // namespace posebench::cli
