#include "gate/gate_checks.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace posebench::gate_internal {
namespace {

// A drop passes when drop <= limit * (1 + kRelativeSlack): share limits are compared after the
// fraction -> percent conversion, whose last-bit rounding must not fail a drop exactly at the
// limit. A zero limit stays exact (any drop fails).
constexpr double kRelativeSlack = 1e-9;

std::string Points(double v) { return fmt::format("{:.3f}", v); }

// A check of `quantity` (in `unit`) of `object` of `method`, its numbers and verdict to fill in.
GateCheck NewCheck(const std::string& method, const std::string& object, std::string quantity,
                   std::string unit, GateCheckKind kind) {
  GateCheck check;
  check.method = method;
  check.object = object;
  check.quantity = std::move(quantity);
  check.unit = std::move(unit);
  check.kind = kind;
  return check;
}

}  // namespace

GateCheck DropCheck(const GateOptions& options, const std::string& method,
                    const std::string& object, GateMetric metric, double b_stored,
                    double c_stored) {
  const double scale = GateUnitsScale(metric);
  GateCheck check =
      NewCheck(method, object, GateMetricName(metric), GateUnitName(metric), GateCheckKind::kDrop);
  check.baseline = b_stored * scale;
  check.current = c_stored * scale;
  // Subtract in stored units so the sign is exact (a zero limit fails any drop at all).
  check.delta = (c_stored - b_stored) * scale;
  check.limit = options.DropLimit(object, metric);
  const double drop = -check.delta;
  if (drop > check.limit * (1.0 + kRelativeSlack)) {
    check.verdict = GateVerdict::kFail;
    check.reason = fmt::format("dropped by {} > limit {}", Points(drop), Points(check.limit));
  } else if (options.warn_near_limit > 0.0 && check.limit > 0.0 && drop > 0.0 &&
             drop >= options.warn_near_limit * check.limit) {
    check.verdict = GateVerdict::kWarn;
    check.reason = fmt::format("dropped by {}, at least {:g}% of limit {}", Points(drop),
                               100.0 * options.warn_near_limit, Points(check.limit));
  } else if (options.warn_improvement > 0.0 && check.delta > options.warn_improvement) {
    check.verdict = GateVerdict::kWarn;
    check.reason = fmt::format("improved by {} > {}: consider updating the baseline",
                               Points(check.delta), Points(options.warn_improvement));
  }
  return check;
}

GateCheck ExactCheck(const std::string& method, const std::string& object,
                     const std::string& quantity, const std::string& unit, double b, double c,
                     double scale) {
  GateCheck check = NewCheck(method, object, quantity, unit, GateCheckKind::kExact);
  check.baseline = b * scale;
  check.current = c * scale;
  check.delta = (c - b) * scale;
  check.limit = 0.0;
  // NaN (absent) never equals anything.
  if (!(b == c)) {
    check.verdict = GateVerdict::kFail;
    check.reason = std::isnan(b)   ? "not in the baseline"
                   : std::isnan(c) ? "not in the current file"
                                   : "differs (exact mode: zero tolerance)";
  }
  return check;
}

GateCheck FloorCheck(const std::string& method, const std::string& object, GateMetric metric,
                     double baseline, double current, double min) {
  GateCheck check =
      NewCheck(method, object, GateMetricName(metric), GateUnitName(metric), GateCheckKind::kFloor);
  check.current = current;
  check.baseline = baseline;
  check.delta = check.current - check.baseline;
  check.limit = min;
  if (!(check.current >= min)) {
    check.verdict = GateVerdict::kFail;
    check.reason = fmt::format("below the floor: {} < {}", Points(check.current), Points(min));
  }
  return check;
}

}  // namespace posebench::gate_internal
