// posebench.evaluate, load_results and gate: the CLI's evaluation (eval/run_evaluation.h) and
// gate (gate/gate.h) over Python objects. Results cross as the results file's JSON
// (docs/results-format.md), converted generically, so every field flows through.
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "eval/results.h"
#include "eval/run_evaluation.h"
#include "gate/gate.h"
#include "gate/gate_config.h"
#include "gate/gate_report.h"
#include "loaders/open_dataset.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

py::object ResultsToPython(const ResultsFile& results) {
  std::ostringstream out;
  WriteResultsJson(results, out);
  return JsonToPython(out.str());
}

// A results file's content (a dict, as evaluate returns) or a path (PATH, NAME=PATH or
// PATH:OLD=NEW as the CLI's --baseline / --current take).
ResultsFile ResultsFrom(const py::handle& value, const std::string& what, std::string* source) {
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    const std::string text = py::str(value).cast<std::string>();
    const ResultsArg arg = ParseResultsArg(text);
    *source = arg.path;
    py::gil_scoped_release release;
    return LoadResults(arg);
  }
  if (!py::isinstance<py::dict>(value)) {
    throw InputError(what + ": expected a results dict (posebench.evaluate) or a path");
  }
  *source = what;
  std::istringstream in(PythonToJson(value, what));
  return ReadResultsJson(in, what);
}

std::vector<std::string> MethodTexts(const py::handle& methods) {
  std::vector<std::string> texts;
  if (py::isinstance<py::dict>(methods)) {
    for (const auto& [name, spec] : methods.cast<py::dict>()) {
      texts.push_back(py::str(name).cast<std::string>() + "=" + py::str(spec).cast<std::string>());
    }
  } else if (py::isinstance<py::str>(methods)) {
    texts.push_back(methods.cast<std::string>());
  } else {
    for (const py::handle spec : methods) texts.push_back(py::str(spec).cast<std::string>());
  }
  if (texts.empty()) throw InputError("methods: expected at least one {name: 'FORMAT:PATH'}");
  return texts;
}

py::object Evaluate(const std::string& dataset, const py::object& methods,
                    const std::string& frames, const std::string& layout,
                    const std::string& symmetric, double max_threshold, const std::string& auc,
                    bool by_scene, const std::string& duplicates,
                    const std::string& invalid_estimates, bool allow_missing, bool nearest_rotation,
                    int threads) {
  EvaluateRequest request;
  request.dataset = dataset;
  request.layout = layout;
  request.frames = frames;
  request.methods = MethodTexts(methods);
  request.symmetric = symmetric;
  request.options.summary.max_threshold = max_threshold;
  const std::optional<AucKind> kind = ParseAucKind(auc);
  if (!kind) throw InputError("auc: expected toolbox or exact-area, got '" + auc + "'");
  request.options.summary.auc_kind = *kind;
  request.options.summary.by_scene = by_scene;
  request.options.duplicate_policy = ParseDuplicatePolicy(duplicates);
  if (invalid_estimates != "count" && invalid_estimates != "error") {
    throw InputError("invalid_estimates: expected count or error, got '" + invalid_estimates + "'");
  }
  request.options.invalid_is_error = invalid_estimates == "error";
  request.options.allow_missing = allow_missing;
  request.options.threads = threads;
  request.rotations = nearest_rotation ? RotationMode::kNearestRotation : RotationMode::kAsStored;
  std::string call = fmt::format("posebench.evaluate(dataset='{}', methods=[", dataset);
  for (size_t i = 0; i < request.methods.size(); ++i) {
    call += fmt::format("{}'{}'", i ? ", " : "", request.methods[i]);
  }
  call += fmt::format("], frames='{}')", frames);
  ResultsFile results;
  {
    py::gil_scoped_release release;
    results = RunEvaluation(request);
  }
  results.provenance.command_line = "python: " + call;
  return ResultsToPython(results);
}

// The config (a path, a dict or None) with the keyword arguments over it, checked.
GateOptions GateOptionsFrom(const py::object& config, const GateOverrides& overrides) {
  GateOptions options;
  if (py::isinstance<py::dict>(config)) {
    std::istringstream in(PythonToJson(config, "config"));
    options = ReadGateConfig(in, "config", options);
  } else if (!config.is_none()) {
    options = ReadGateConfig(py::str(config).cast<std::string>(), options);
  }
  options = ApplyGateOverrides(options, overrides);
  std::string error;
  if (!options.Check(&error)) throw InputError(error);
  return options;
}

template <typename T>
std::optional<T> Optional(const py::object& value) {
  if (value.is_none()) return std::nullopt;
  return value.cast<T>();
}

}  // namespace

void BindResults(py::module_& m) {
  m.def("evaluate", &Evaluate, py::arg("dataset"), py::arg("methods"), py::kw_only(),
        py::arg("frames") = "keyframes", py::arg("layout") = "auto",
        py::arg("symmetric") = "densefusion", py::arg("max_threshold") = 0.1,
        py::arg("auc") = "toolbox", py::arg("by_scene") = false,
        py::arg("duplicates") = "highest-score", py::arg("invalid_estimates") = "count",
        py::arg("allow_missing") = false, py::arg("nearest_rotation") = false,
        py::arg("threads") = 0,
        "posebench evaluate from Python: methods {NAME: 'FORMAT:PATH[:OPTION]'} (or a list of "
        "'NAME=FORMAT:PATH[:OPTION]'), the other arguments as evaluate's options "
        "(docs/evaluate.md). Returns the results file's content (docs/results-format.md) as "
        "dicts and lists; infinite errors are None.");
  m.def(
      "load_results",
      [](const std::string& path) {
        std::string source;
        return ResultsToPython(ResultsFrom(py::str(path), "path", &source));
      },
      py::arg("path"),
      "A results file (PATH, NAME=PATH or PATH:OLD=NEW renames), checked as the CLI reads it.");
  m.def(
      "gate",
      [](const py::object& baseline, const py::object& current, const py::object& config,
         const py::object& metrics, const py::object& methods, const py::object& objects,
         const py::object& max_drop, const py::object& per_object_max_drop,
         const py::object& floors, bool exact, bool allow_count_change, bool allow_symmetric_change,
         bool require_significance, bool min_detectable, const py::object& warn_improvement,
         const py::object& warn_near_limit) {
        using Strings = std::vector<std::string>;
        GateOverrides o;
        if (!metrics.is_none()) o.metrics = ParseGateMetricList(metrics.cast<Strings>(), "metrics");
        o.methods = Optional<Strings>(methods);
        o.objects = Optional<Strings>(objects);
        o.max_drop = Optional<double>(max_drop);
        o.per_object_max_drop = Optional<double>(per_object_max_drop);
        o.warn_improvement = Optional<double>(warn_improvement);
        o.warn_near_limit = Optional<double>(warn_near_limit);
        o.floors = Optional<Strings>(floors).value_or(Strings{});
        o.exact = exact;
        o.allow_count_change = allow_count_change;
        o.allow_symmetric_change = allow_symmetric_change;
        o.require_significance = require_significance;
        o.min_detectable = min_detectable;
        const GateOptions options = GateOptionsFrom(config, o);
        std::string baseline_source;
        std::string current_source;
        const ResultsFile b = ResultsFrom(baseline, "baseline", &baseline_source);
        const ResultsFile c = ResultsFrom(current, "current", &current_source);
        std::ostringstream out;
        {
          py::gil_scoped_release release;
          WriteGateJson(RunGate(b, c, options, baseline_source, current_source), out);
        }
        py::dict verdict = JsonToPython(out.str());
        py::list failing;
        for (const py::handle check : verdict["checks"]) {
          if (check["verdict"].cast<std::string>() == "fail") failing.append(check);
        }
        verdict["passed"] = verdict["verdict"].cast<std::string>() == "pass";
        verdict["failing"] = failing;
        return verdict;
      },
      py::arg("baseline"), py::arg("current"), py::kw_only(), py::arg("config") = py::none(),
      py::arg("metrics") = py::none(), py::arg("methods") = py::none(),
      py::arg("objects") = py::none(), py::arg("max_drop") = py::none(),
      py::arg("per_object_max_drop") = py::none(), py::arg("floors") = py::none(),
      py::arg("exact") = false, py::arg("allow_count_change") = false,
      py::arg("allow_symmetric_change") = false, py::arg("require_significance") = false,
      py::arg("min_detectable") = false, py::arg("warn_improvement") = py::none(),
      py::arg("warn_near_limit") = py::none(),
      "posebench gate from Python (docs/ci-gates.md): baseline and current are results dicts "
      "or paths; config a gate config path or dict; the others as the CLI's flags (limits in "
      "points). Returns the verdict (schema posebench.gate/1) plus 'passed' (bool) and "
      "'failing' (the failing checks).");
}

}  // namespace posebench::python
