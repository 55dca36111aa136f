// posebench gate: fail CI when accuracy regresses against a baseline (docs/ci-gates.md).
// Thin: parses flags into GateOptions (defaults < --config file < flags), runs the library's
// RunGate and prints with its reporters. Exit 0 pass, 1 regression, 2 unusable input (thrown).
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "eval/results.h"
#include "gate/gate.h"
#include "gate/gate_config.h"
#include "gate/gate_report.h"
#include "tools/command.h"
#include "tools/flags.h"

namespace posebench::cli {
namespace {

struct GateFlags {
  std::string baseline;
  std::string current;
  std::string config;
  std::vector<std::string> metrics;
  std::vector<std::string> methods;
  std::vector<std::string> objects;
  std::vector<std::string> floors;
  double max_drop = 0.0;
  double per_object_max_drop = 0.0;
  double bop_max_drop = 0.0;
  CLI::Option* bop_max_drop_opt = nullptr;
  double bop_per_object_max_drop = 0.0;
  CLI::Option* bop_per_object_opt = nullptr;
  double warn_improvement = 0.0;
  double warn_near_limit = 0.0;
  bool exact = false;
  bool allow_count_change = false;
  bool allow_symmetric_change = false;
  bool require_significance = false;
  bool min_detectable = false;
  std::string correction;
  CLI::Option* correction_opt = nullptr;  // set: overrides the config's "correction"
  bool verbose = false;
  bool quiet = false;
  std::string format = "text";
  bool json = false;
  std::string json_out;
  // Which flags were given (CLI11 options), so that only those override the config.
  CLI::Option* metrics_opt = nullptr;
  CLI::Option* methods_opt = nullptr;
  CLI::Option* objects_opt = nullptr;
  CLI::Option* max_drop_opt = nullptr;
  CLI::Option* per_object_opt = nullptr;
  CLI::Option* warn_improvement_opt = nullptr;
  CLI::Option* warn_near_limit_opt = nullptr;
};

GateOptions BuildOptions(const GateFlags& f) {
  GateOptions options;
  if (!f.config.empty()) options = ReadGateConfig(f.config, options);
  GateOverrides o;
  if (f.metrics_opt->count() > 0) o.metrics = ParseGateMetricList(f.metrics, "--metric");
  if (f.methods_opt->count() > 0) o.methods = f.methods;
  if (f.objects_opt->count() > 0) o.objects = f.objects;
  if (f.max_drop_opt->count() > 0) o.max_drop = f.max_drop;
  if (f.per_object_opt->count() > 0) o.per_object_max_drop = f.per_object_max_drop;
  if (f.bop_max_drop_opt->count() > 0) o.bop_max_drop = f.bop_max_drop;
  if (f.bop_per_object_opt->count() > 0) o.bop_per_object_max_drop = f.bop_per_object_max_drop;
  if (f.warn_improvement_opt->count() > 0) o.warn_improvement = f.warn_improvement;
  if (f.warn_near_limit_opt->count() > 0) o.warn_near_limit = f.warn_near_limit;
  o.floors = f.floors;
  o.exact = f.exact;
  o.allow_count_change = f.allow_count_change;
  o.allow_symmetric_change = f.allow_symmetric_change;
  o.require_significance = f.require_significance;
  o.min_detectable = f.min_detectable;
  if (f.correction_opt->count() > 0) o.correction = ParsePCorrection(f.correction).value();
  options = ApplyGateOverrides(options, o);
  // A config file's values are checked (and named) by ReadGateConfig; what fails here came
  // from a flag.
  CheckOptions(options, FlagNames()
                            .Add("metrics", "--metric")
                            .Add("max_drop", "--max-drop")
                            .Add("per_object_max_drop", "--per-object-max-drop")
                            .Add("bop_max_drop", "--bop-max-drop")
                            .Add("bop_per_object_max_drop", "--bop-per-object-max-drop")
                            .Add("floors", "--floor")
                            .Add("warn_improvement", "--warn-improvement")
                            .Add("warn_near_limit", "--warn-near-limit")
                            .Add("exact", "--exact")
                            .Add("require_significance", "--require-significance")
                            .Add("min_detectable", "--min-detectable")
                            .Add("allow_symmetric_change", "--allow-symmetric-change"));
  return options;
}

int RunGateCommand(const GateFlags& f) {
  if (!f.json_out.empty()) CheckFileOutput(f.json_out, "--json-out");
  const GateOptions options = BuildOptions(f);
  const ResultsArg baseline_arg = ParseResultsArg(f.baseline);
  const ResultsArg current_arg = ParseResultsArg(f.current);
  const ResultsFile baseline = LoadResults(baseline_arg);
  const ResultsFile current = LoadResults(current_arg);
  const GateResult result =
      RunGate(baseline, current, options, baseline_arg.path, current_arg.path);
  // With --json, stdout carries only the JSON verdict; the table goes to stderr.
  std::ostream& human = f.json ? std::cerr : std::cout;
  if (!f.quiet) WriteGateText(result, human, f.verbose);
  if (f.format == "github") WriteGateGithub(result, human);
  if (f.json) WriteGateJson(result, std::cout);
  if (!f.json_out.empty()) {
    WriteFileAtomically(f.json_out, [&](std::ostream& out) { WriteGateJson(result, out); });
  }
  return result.ExitCode();
}

}  // namespace

Command GateCommand() {
  return {"gate", CommandSummary("gate"), [](CLI::App& app) -> RunFunction {
            auto f = std::make_shared<GateFlags>();
            const GateOptions defaults;
            f->max_drop = defaults.max_drop;
            f->per_object_max_drop = defaults.per_object_max_drop;
            f->warn_improvement = defaults.warn_improvement;
            f->warn_near_limit = defaults.warn_near_limit;
            std::string default_metrics;
            for (GateMetric m : defaults.metrics) {
              default_metrics += (default_metrics.empty() ? "" : ",") + GateMetricName(m);
            }
            app.description(
                "Compare the summaries of two results files (posebench evaluate --out). Exit 0 "
                "when every check holds, 1 on a regression, 2 on unusable input (files evaluated "
                "under different conventions included). Limits, floors and deltas are in points: "
                "AUCs x100, shares (*_lt_2cm) in percent, BOP19 ARs x100. Precedence: defaults < "
                "--config file < flags. See docs/ci-gates.md.");
            app.add_option("--baseline", f->baseline,
                           "the reference results file (committed); PATH, NAME=PATH or "
                           "PATH:OLD=NEW renames methods on load")
                ->required();
            app.add_option("--current", f->current,
                           "the results file of the change under test; PATH, NAME=PATH or "
                           "PATH:OLD=NEW")
                ->required();
            app.add_option("--config", f->config, "gate config JSON (docs/ci-gates.md)")
                ->check(CLI::ExistingFile);
            f->metrics_opt =
                app.add_option("--metric", f->metrics,
                               "metrics to gate, comma-separated: add_auc, adds_auc, "
                               "add_or_adds_auc, add_lt_2cm, adds_lt_2cm, all; the "
                               "BOP19 ARs ar, ar_vsd, ar_mssd, ar_mspd, bop19 (the four)")
                    ->delimiter(',')
                    ->default_str(default_metrics);
            f->max_drop_opt =
                app.add_option("--max-drop", f->max_drop, "allowed drop of the ALL row, points")
                    ->capture_default_str();
            f->bop_max_drop_opt = app.add_option(
                "--bop-max-drop", f->bop_max_drop,
                "also gate every BOP19 Average Recall the baseline has (evaluate --metrics "
                "bop19: AR, AR_VSD, AR_MSSD, AR_MSPD, ALL and per object): allowed drop of the "
                "ALL row, points (AR x100; default --max-drop)");
            f->bop_per_object_opt =
                app.add_option("--bop-per-object-max-drop", f->bop_per_object_max_drop,
                               "allowed drop of each BOP19 AR on an object row, points (default "
                               "--per-object-max-drop)");
            f->per_object_opt = app.add_option("--per-object-max-drop", f->per_object_max_drop,
                                               "allowed drop of each object row, points")
                                    ->capture_default_str();
            f->objects_opt = app.add_option("--objects", f->objects,
                                            "object rows to gate, comma-separated, ALL included "
                                            "by name (default: every row of the baseline)")
                                 ->delimiter(',');
            f->methods_opt = app.add_option("--methods", f->methods,
                                            "methods to gate, comma-separated (default: every "
                                            "method of the baseline)")
                                 ->delimiter(',');
            app.add_option("--floor", f->floors,
                           "absolute floor [METHOD/][OBJECT:]METRIC=MIN, repeatable, added to "
                           "the config's floors (e.g. adds_auc=85)");
            app.add_flag("--exact", f->exact,
                         "zero tolerance: fail on any difference, up or down, of any summary "
                         "number (golden files)");
            f->warn_improvement_opt =
                app.add_option("--warn-improvement", f->warn_improvement,
                               "warn when a value improves by more than this many points; 0 "
                               "disables")
                    ->capture_default_str();
            f->warn_near_limit_opt =
                app.add_option("--warn-near-limit", f->warn_near_limit,
                               "warn when a passing drop uses at least this fraction of its "
                               "limit; 0 disables")
                    ->capture_default_str();
            app.add_flag("--allow-count-change", f->allow_count_change,
                         "gate even when the ground-truth instances (an object's count n, or "
                         "which instances) differ between the files (otherwise exit 2)");
            app.add_flag("--allow-symmetric-change", f->allow_symmetric_change,
                         "gate files evaluated with different --symmetric sets; only with "
                         "--metric limited to ADD and ADD-S metrics (otherwise exit 2)");
            app.add_flag("--require-significance", f->require_significance,
                         "a drop over its limit fails only when the paired bootstrap test finds "
                         "it significant after the --correction over every test of the run; "
                         "otherwise it warns (docs/statistics.md)");
            f->correction_opt = AddCorrectionOption(
                app, f->correction, "every significance test of the run (all checks)");
            app.add_flag("--min-detectable", f->min_detectable,
                         "warn where the test set cannot detect a drop of the limit: half the "
                         "width of the paired change's interval exceeds it");
            app.add_option("--format", f->format,
                           "text, or github to add ::error/::warning annotation lines")
                ->check(OneOf({"text", "github"}, "format"))
                ->capture_default_str();
            app.add_flag("--verbose", f->verbose,
                         "list every check (failing, warned, ok) and every note, not only the "
                         "failures and the summary line");
            app.add_flag("--quiet", f->quiet,
                         "print no table and no summary line (errors still go to stderr; "
                         "--json, --json-out and --format github are still written)");
            app.add_flag("--json", f->json,
                         "write the machine-readable verdict to stdout (the table goes to "
                         "stderr)");
            app.add_option("--json-out", f->json_out, "also write the JSON verdict to this file");
            return [f] { return RunGateCommand(*f); };
          }};
}

}  // namespace posebench::cli
