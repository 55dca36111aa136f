#include "gate/gate_report.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/json_output.h"
#include "eval/results.h"

namespace posebench {
namespace {

// Three decimals, unless two different values would print alike: then the shortest text that
// round-trips, so an exact-mode failure never shows two identical numbers.
std::string FormatValue(double v, bool count, bool full) {
  if (std::isnan(v)) return "-";
  if (count) return fmt::format("{:.0f}", v);
  return full ? fmt::format("{}", v) : fmt::format("{:.3f}", v);
}

std::string FormatDelta(double v, bool count, bool full) {
  if (std::isnan(v)) return "-";
  if (count) return fmt::format("{:+.0f}", v);
  return full ? fmt::format("{:+}", v) : fmt::format("{:+.3f}", v);
}

bool NeedsFullPrecision(const GateCheck& c) {
  return c.baseline != c.current && !std::isnan(c.baseline) && !std::isnan(c.current) &&
         fmt::format("{:.3f}", c.baseline) == fmt::format("{:.3f}", c.current);
}

std::string FormatLimit(const GateCheck& c) {
  switch (c.kind) {
    case GateCheckKind::kDrop:
      return fmt::format("drop<={:.3f}", c.limit);
    case GateCheckKind::kFloor:
      return fmt::format(">={:.3f}", c.limit);
    case GateCheckKind::kExact:
      return "==";
  }
  return "?";
}

std::string SummaryLine(const GateResult& r) {
  return fmt::format("{}: {} failed, {} warnings, {} ok of {} checks", r.Passed() ? "PASS" : "FAIL",
                     r.Count(GateVerdict::kFail), r.Count(GateVerdict::kWarn),
                     r.Count(GateVerdict::kOk), r.checks.size());
}

std::string Subject(const GateCheck& c) {
  return fmt::format("{} {} {}", c.method, c.object, c.quantity);
}

std::string AnnotationMessage(const GateCheck& c) {
  const bool count = c.unit == "count";
  const bool full = NeedsFullPrecision(c);
  return fmt::format("{}: {} (baseline {}, current {}, delta {} {}, limit {})", Subject(c),
                     c.reason, FormatValue(c.baseline, count, full),
                     FormatValue(c.current, count, full), FormatDelta(c.delta, count, full), c.unit,
                     FormatLimit(c));
}

nlohmann::ordered_json Number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string EscapeGithubMessage(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '%') {
      out += "%25";
    } else if (ch == '\r') {
      out += "%0D";
    } else if (ch == '\n') {
      out += "%0A";
    } else {
      out += ch;
    }
  }
  return out;
}

std::string EscapeGithubProperty(const std::string& text) {
  std::string out;
  for (char ch : EscapeGithubMessage(text)) {
    if (ch == ':') {
      out += "%3A";
    } else if (ch == ',') {
      out += "%2C";
    } else {
      out += ch;
    }
  }
  return out;
}

void WriteGateText(const GateResult& result, std::ostream& out, bool verbose) {
  const std::vector<std::string> header = {"verdict", "method", "object", "metric", "baseline",
                                           "current", "delta",  "limit",  "reason"};
  std::vector<std::vector<std::string>> rows;
  for (const GateCheck* c : result.Ordered()) {
    if (!verbose && c->verdict != GateVerdict::kFail) continue;
    const bool count = c->unit == "count";
    const bool full = NeedsFullPrecision(*c);
    rows.push_back({GateVerdictName(c->verdict), c->method, c->object, c->quantity,
                    FormatValue(c->baseline, count, full), FormatValue(c->current, count, full),
                    FormatDelta(c->delta, count, full), FormatLimit(*c), c->reason});
  }
  std::vector<size_t> width(header.size());
  for (size_t i = 0; i < header.size(); ++i) width[i] = header[i].size();
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  // Numbers right-aligned, text left-aligned; no trailing spaces.
  auto print = [&](const std::vector<std::string>& row) {
    std::string line;
    for (size_t i = 0; i < row.size(); ++i) {
      const bool numeric = i >= 4 && i <= 6;
      if (i + 1 == row.size()) {
        line += row[i];
      } else {
        line += numeric ? fmt::format("{:>{}}  ", row[i], width[i])
                        : fmt::format("{:<{}}  ", row[i], width[i]);
      }
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  };
  out << fmt::format("posebench gate: baseline {} vs current {}{}\n", result.baseline_source,
                     result.current_source, result.options.exact ? " (exact mode)" : "");
  if (!rows.empty()) {
    const bool bop =
        std::any_of(result.checks.begin(), result.checks.end(), [](const GateCheck& c) {
          const std::optional<GateMetric> m = ParseGateMetric(c.quantity);
          return m && m->IsBop();
        });
    out << "units: AUCs in points (x100), shares (*_lt_2cm) in percent, "
        << (bop ? "BOP19 ARs in points (x100), " : "") << "counts as integers\n";
    print(header);
    for (const auto& row : rows) print(row);
  }
  if (verbose) {
    for (const std::string& note : result.notes) out << "note: " << note << '\n';
  } else {
    for (const std::string& note : result.headline_notes) out << "note: " << note << '\n';
  }
  std::string hidden;
  if (!verbose && (result.Count(GateVerdict::kWarn) > 0 || result.Count(GateVerdict::kOk) > 0 ||
                   !result.notes.empty())) {
    hidden = fmt::format(" ({} notes; --verbose lists every check and note)", result.notes.size());
  }
  out << "posebench gate: " << SummaryLine(result) << hidden << '\n';
}

void WriteGateGithub(const GateResult& result, std::ostream& out) {
  for (const GateCheck* c : result.Ordered()) {
    if (c->verdict == GateVerdict::kOk) continue;
    const char* level = c->verdict == GateVerdict::kFail ? "error" : "warning";
    out << "::" << level << " title=" << EscapeGithubProperty("posebench gate " + Subject(*c))
        << "::" << EscapeGithubMessage(AnnotationMessage(*c)) << '\n';
  }
  for (const std::string& note : result.notes) {
    out << "::notice title=posebench gate::" << EscapeGithubMessage(note) << '\n';
  }
}

void WriteGateJson(const GateResult& result, std::ostream& out) {
  using nlohmann::ordered_json;
  const GateOptions& o = result.options;
  ordered_json root;
  root["schema"] = "posebench.gate/1";
  root["verdict"] = result.Passed() ? "pass" : "fail";
  root["exit_code"] = result.ExitCode();
  root["baseline"] = result.baseline_source;
  root["current"] = result.current_source;
  ordered_json metrics = ordered_json::array();
  for (GateMetric m : o.metrics) metrics.push_back(GateMetricName(m));
  const auto optional = [](const std::optional<double>& v) {
    return v ? ordered_json(*v) : ordered_json(nullptr);
  };
  root["settings"] = ordered_json{{"exact", o.exact},
                                  {"metrics", metrics},
                                  {"max_drop", o.max_drop},
                                  {"per_object_max_drop", o.per_object_max_drop},
                                  {"bop_max_drop", optional(o.bop_max_drop)},
                                  {"bop_per_object_max_drop", optional(o.bop_per_object_max_drop)},
                                  {"warn_improvement", o.warn_improvement},
                                  {"warn_near_limit", o.warn_near_limit},
                                  {"allow_count_change", o.allow_count_change},
                                  {"allow_symmetric_change", o.allow_symmetric_change},
                                  {"require_significance", o.require_significance},
                                  {"min_detectable", o.min_detectable},
                                  {"correction", PCorrectionName(o.correction)}};
  root["counts"] = ordered_json{{"checks", result.checks.size()},
                                {"failed", result.Count(GateVerdict::kFail)},
                                {"warnings", result.Count(GateVerdict::kWarn)},
                                {"ok", result.Count(GateVerdict::kOk)}};
  ordered_json checks = ordered_json::array();
  for (const GateCheck* c : result.Ordered()) {
    ordered_json check = ordered_json{{"verdict", c->verdict == GateVerdict::kFail   ? "fail"
                                                  : c->verdict == GateVerdict::kWarn ? "warn"
                                                                                     : "ok"},
                                      {"kind", GateCheckKindName(c->kind)},
                                      {"method", c->method},
                                      {"object", c->object},
                                      {"metric", c->quantity},
                                      {"unit", c->unit},
                                      {"baseline", Number(c->baseline)},
                                      {"current", Number(c->current)},
                                      {"delta", Number(c->delta)},
                                      {"limit", c->limit},
                                      {"reason", c->reason}};
    // Only under --require-significance / --min-detectable (docs/ci-gates.md).
    if (!std::isnan(c->p_value)) {
      check["ci"] = ordered_json::array({c->ci_lo, c->ci_hi});
      check["p_value"] = c->p_value;
      check["p_adjusted"] = Number(c->p_adjusted);
      check["p_text"] = FormatPValue(c->p_value, result.resamples);
    }
    if (c->units > 0) check["units"] = c->units;
    checks.push_back(std::move(check));
  }
  root["checks"] = std::move(checks);
  root["notes"] = result.notes;
  out << DumpJson(root, 1) << '\n';
}

}  // namespace posebench
