// posebench.compare_paired (docs/statistics.md): `posebench compare --paired A,B` as data, over
// results dicts or paths (eval/summary.h ComparePaired under the results' bootstrap settings).
#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "eval/bootstrap.h"
#include "eval/results.h"
#include "eval/summary.h"
#include "gate/gate_config.h"
#include "metrics/symmetry.h"
#include "python/bindings.h"
#include "python/inputs.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

struct PairedInputs {
  std::vector<ResultsFile> files;
  std::vector<std::string> sources;
};

PairedInputs PairedInputsFrom(const py::object& results) {
  PairedInputs in;
  std::vector<py::handle> items;
  if (py::isinstance<py::dict>(results) || py::isinstance<py::str>(results) ||
      py::hasattr(results, "__fspath__")) {
    items.push_back(results);
  } else if (py::isinstance<py::iterable>(results)) {
    for (const py::handle item : results) items.push_back(item);
  } else {
    throw py::type_error("results: expected a results dict, a path, or a list of them");
  }
  if (items.empty()) throw InputError("results: expected at least one results dict or path");
  for (size_t i = 0; i < items.size(); ++i) {
    std::string source;
    const std::string what = items.size() == 1 ? "results" : fmt::format("results[{}]", i);
    in.files.push_back(ResultsFrom(items[i], what, &source));
    in.sources.push_back(source);
  }
  return in;
}

// The method `name` (parameter `param`) in the inputs: file index and result.
std::pair<size_t, const MethodResult*> FindPairedMethod(const PairedInputs& in,
                                                        const std::string& name,
                                                        const std::string& param) {
  std::vector<std::string> names;
  std::optional<std::pair<size_t, const MethodResult*>> found;
  for (size_t f = 0; f < in.files.size(); ++f) {
    for (const MethodResult& m : in.files[f].methods) {
      names.push_back(m.name);
      if (m.name != name) continue;
      if (found) {
        throw InputError(
            fmt::format("{}: expected each method name once, got method '{}' in {} and in {} "
                        "(rename one: 'PATH:OLD=NEW')",
                        param, name, in.sources[found->first], in.sources[f]));
      }
      found = std::make_pair(f, &m);
    }
  }
  if (!found) {
    throw InputError(fmt::format("{}: unknown method '{}' (the results hold: {})", param, name,
                                 fmt::join(names, ", ")));
  }
  if (found->second->instances.empty()) {
    throw InputError(in.sources[found->first], fmt::format("method '{}': instances", name),
                     "per-instance records, which the paired bootstrap resamples (this file "
                     "has none: trimmed?)");
  }
  return *found;
}

// posebench compare --paired A,B as data: ComparePaired (eval/summary.h) under the files'
// bootstrap settings (PairedBootstrapSettings), as BuildPairedTable runs it.
py::dict ComparePairedToPython(const py::object& results, const std::string& a,
                               const std::string& b, const py::object& metrics,
                               const py::object& symmetric, const std::string& correction) {
  const std::optional<PCorrection> corr = ParsePCorrection(correction);
  if (!corr) {
    throw InputError(
        fmt::format("correction: expected holm, bonferroni or none, got '{}'", correction));
  }
  if (a == b) {
    throw InputError(fmt::format("a, b: expected two different methods, got '{}' twice", a));
  }
  const PairedInputs in = PairedInputsFrom(results);
  const auto [fa, ma] = FindPairedMethod(in, a, "a");
  const auto [fb, mb] = FindPairedMethod(in, b, "b");
  std::optional<std::vector<SummaryMetric>> chosen;
  if (!metrics.is_none()) {
    chosen.emplace();
    for (const GateMetric m : ParseGateMetricList(StringListArg(metrics, "metrics"), "metrics")) {
      if (m.IsBop()) {
        throw InputError(fmt::format(
            "metrics: {} is a BOP19 AR, which has no per-instance records to pair: expected "
            "summary metrics (add_auc, adds_auc, add_or_adds_auc, add_lt_2cm, adds_lt_2cm)",
            GateMetricName(m)));
      }
      chosen->push_back(m.summary());
    }
  }
  SummaryOptions options = in.files[fa].options;
  if (!symmetric.is_none()) {
    options.symmetric = ParseSymmetricSet(StringArg(symmetric, "symmetric"), ObjectClasses::Ycbv());
  } else {
    options.symmetric = in.files.front().options.symmetric;
  }
  options.bootstrap =
      PairedBootstrapSettings(in.files[fb], in.files[fa], in.sources[fb], in.sources[fa]);
  std::vector<PairedRowComparison> rows;
  Summary summary_a;
  Summary summary_b;
  {
    py::gil_scoped_release release;
    rows = ComparePaired(ma->instances, mb->instances, options, in.sources[fb]);
    // The two methods' own values under the same symmetric set (the table's A and B columns).
    SummaryOptions plain = options;
    plain.bootstrap.resamples = 0;
    plain.by_scene = false;
    summary_a = Summarize(ma->instances, plain);
    summary_b = Summarize(mb->instances, plain);
  }
  const BootstrapOptions& boot = options.bootstrap;
  py::dict settings;
  settings["resamples"] = boot.resamples;
  settings["unit"] = BootstrapUnitName(boot.unit);
  settings["block_frames"] = boot.block_frames;
  settings["auto_block"] = boot.auto_block;
  settings["min_units"] = boot.min_units;
  settings["seed"] = boot.seed;
  settings["confidence"] = boot.confidence;
  // The family of tests: every tested (row, metric) returned; adjusted as compare --paired.
  std::vector<double> family;
  for (const PairedRowComparison& row : rows) {
    if (row.too_few_units) continue;
    for (const auto& [metric, p] : row.metrics) {
      if (!chosen || std::find(chosen->begin(), chosen->end(), metric) != chosen->end()) {
        family.push_back(p.p_value);
      }
    }
  }
  const std::vector<double> adjusted = family.size() > 1 ? AdjustPValues(family, *corr) : family;
  size_t test = 0;
  py::dict out_rows;
  for (const PairedRowComparison& row : rows) {
    py::dict values;
    for (const auto& entry : row.metrics) {
      const SummaryMetric metric = entry.first;
      const PairedResult& p = entry.second;
      if (chosen && std::find(chosen->begin(), chosen->end(), metric) == chosen->end()) continue;
      py::dict v;
      const auto value_of = [&](const Summary& s) -> py::object {
        const auto it = s.rows.find(row.object);
        if (it == s.rows.end()) return py::none();
        const std::optional<double> x = SummaryMetricValue(it->second, metric);
        return x ? py::object(py::float_(*x)) : py::object(py::none());
      };
      v["a"] = value_of(summary_a);
      v["b"] = value_of(summary_b);
      v["diff"] = p.delta;
      if (row.too_few_units) {  // n/a: no interval, no test
        for (const char* key : {"ci_low", "ci_high", "p_value", "p_adjusted"}) v[key] = py::none();
        v["p_text"] = fmt::format("n/a ({} units)", row.units);
        v["significant"] = py::none();
      } else {
        const double adj = adjusted[test++];
        v["ci_low"] = p.ci.lo;
        v["ci_high"] = p.ci.hi;
        v["p_value"] = p.p_value;
        v["p_adjusted"] = adj;
        v["p_text"] = FormatPValue(p.p_value, boot.resamples);
        v["significant"] = adj < 1.0 - boot.confidence;
      }
      values[SummaryMetricName(metric)] = v;
    }
    py::dict r;
    r["n"] = row.n;
    r["units"] = row.units;
    r["too_few_units"] = row.too_few_units;
    r["metrics"] = values;
    out_rows[py::str(row.object)] = r;
  }
  py::dict out;
  out["a"] = a;
  out["b"] = b;
  out["bootstrap"] = settings;
  out["correction"] = family.size() > 1 ? PCorrectionName(*corr) : "none";
  out["tests"] = family.size();
  out["rows"] = out_rows;
  return out;
}

}  // namespace

void BindPaired(py::module_& m) {
  m.def("compare_paired", &ComparePairedToPython, py::arg("results"), py::arg("a"), py::arg("b"),
        py::kw_only(), py::arg("metrics") = py::none(), py::arg("symmetric") = py::none(),
        py::arg("correction") = "holm",
        "posebench compare --paired A,B from Python (docs/statistics.md): method a minus method b "
        "per object and ALL with the paired bootstrap interval and p-value, resampling the same "
        "units for both under the results' bootstrap settings. results: a results dict or path, "
        "or a list of them, holding both methods with their instances; metrics: a name or list "
        "(default all); symmetric: re-score ADD(-S) with this preset or list; correction: holm, "
        "bonferroni or none over every tested (row, metric). Returns {a, b, bootstrap, "
        "correction, tests, rows: {object: {n, units, too_few_units, metrics: {name: {a, b, "
        "diff, ci_low, ci_high, p_value, p_adjusted, p_text, significant}}}}} (rows over fewer "
        "than min_units units: None and p_text 'n/a (k units)'); values in the results' units "
        "(AUCs x100, shares fractions).");
}

}  // namespace posebench::python
