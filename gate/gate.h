// posebench gate: compares the summaries of two results files (eval/results.h) and decides
// whether the current one regressed against the baseline (docs/ci-gates.md). Pure functions of
// ResultsFile values; reporters (gate/gate_report.h) print the decision.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "eval/results.h"
#include "gate/gate_config.h"

namespace posebench {

enum class GateCheckKind { kDrop, kFloor, kExact };
// Ordered by severity: reporters print kFail rows first.
enum class GateVerdict { kFail, kWarn, kOk };
const char* GateCheckKindName(GateCheckKind kind);  // "drop", "floor", "exact"
const char* GateVerdictName(GateVerdict verdict);   // "FAIL", "warn", "ok"

// One checked value. Numbers are in gate units (gate/gate_config.h): `unit` says which.
struct GateCheck {
  std::string method;
  std::string object;    // an object row, "ALL", or in exact mode "mean_of_objects" / "events"
  std::string quantity;  // a metric name, or in exact mode "n", "misses", "estimates", ...
  std::string unit;      // "points" (AUC x100), "percent" (shares), "count"
  GateCheckKind kind = GateCheckKind::kDrop;
  double baseline = 0.0;  // NaN when the baseline lacks the value (floor, exact extra row)
  double current = 0.0;   // NaN when the current file lacks the value (exact extra row)
  double delta = 0.0;     // current - baseline; NaN when either is NaN
  double limit = 0.0;     // drop: the allowed drop; floor: the minimum; exact: 0
  GateVerdict verdict = GateVerdict::kOk;
  std::string reason;  // why it failed or warned; empty when ok
  // Drop checks under GateOptions::Paired(): the paired bootstrap of the change (gate units);
  // NaN otherwise.
  double ci_lo = std::numeric_limits<double>::quiet_NaN();
  double ci_hi = std::numeric_limits<double>::quiet_NaN();
  double p_value = std::numeric_limits<double>::quiet_NaN();
  // p_value adjusted for the run's family of tests (GateOptions::correction); NaN when untested.
  double p_adjusted = std::numeric_limits<double>::quiet_NaN();
  int64_t units = 0;  // the bootstrap units of the paired test (0 without one)
};

struct GateResult {
  std::string baseline_source;
  std::string current_source;
  GateOptions options;
  std::vector<GateCheck> checks;   // in check order: method, object (ALL first), metric
  std::vector<std::string> notes;  // reported events that are not failures
  // The notes a reader must see even without --verbose (also in `notes`): which file lacks
  // intervals, and the correction the significance tests used.
  std::vector<std::string> headline_notes;
  // The significance tests of the run: how many, and the resamples they used (for printing p).
  int tests = 0;
  int resamples = 0;

  int Count(GateVerdict verdict) const;
  bool Passed() const { return Count(GateVerdict::kFail) == 0; }
  // 0 when every check holds, 1 on a regression (main maps input errors to 2).
  int ExitCode() const { return Passed() ? 0 : 1; }
  // The checks, failing first, then warnings, then ok, each in check order.
  std::vector<const GateCheck*> Ordered() const;
};

// Runs every check of `options` (see GateOptions). Throws InputError naming the file (by its
// source name) for unusable input: an unknown results schema (not /2 or /1), a method or object
// to check that the baseline or the current file lacks, a floor on a missing method or object,
// a non-finite value, a changed instance count n (unless options.allow_count_change or exact).
// BOP19 ARs (GateOptions::metrics, bop_max_drop) are checked per method after its summary rows,
// by the same rules (gate/gate_checks.h AddBop19MethodChecks says what is unusable there).
// Throws UsageError when options fail GateOptions::Check.
GateResult RunGate(const ResultsFile& baseline, const ResultsFile& current,
                   const GateOptions& options, const std::string& baseline_source = "baseline",
                   const std::string& current_source = "current");

}  // namespace posebench
