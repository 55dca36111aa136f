// posebench.evaluate, load_results and gate: the CLI's evaluation (eval/run_evaluation.h) and
// gate (gate/gate.h) over Python objects. Results cross as the results file's JSON
// (docs/results-format.md), converted generically, so every field flows through.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "core/object_classes.h"
#include "eval/results.h"
#include "eval/run_evaluation.h"
#include "eval/summary.h"
#include "gate/gate.h"
#include "gate/gate_config.h"
#include "gate/gate_report.h"
#include "loaders/open_dataset.h"
#include "metrics/symmetry.h"
#include "python/bindings.h"
#include "python/bop_depth_capsule.h"
#include "python/inputs.h"

namespace py = pybind11;

namespace posebench::python {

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

namespace {

py::object ResultsToPython(const ResultsFile& results) {
  std::ostringstream out;
  WriteResultsJson(results, out);
  return JsonToPython(out.str());
}

std::vector<std::string> MethodTexts(const py::handle& methods) {
  std::vector<std::string> texts;
  if (py::isinstance<py::dict>(methods)) {
    for (const auto& [name, spec] : methods.cast<py::dict>()) {
      texts.push_back(StringArg(name, "methods") + "=" + StringArg(spec, "methods"));
    }
  } else {
    texts = StringListArg(methods, "methods");
  }
  if (texts.empty()) throw InputError("methods: expected at least one {name: 'FORMAT:PATH'}");
  return texts;
}

// The Python names of the options and flags the library's messages name.
const std::vector<std::pair<std::string, std::string>>& EvaluateNames() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"EvaluateOptions.summary.max_threshold", "max_threshold"},
      {"EvaluateOptions.threads", "threads"},
      {"EvaluateOptions.summary.bootstrap.resamples", "bootstrap"},
      {"EvaluateOptions.summary.bootstrap.block_frames", "bootstrap_block"},
      {"EvaluateOptions.summary.bootstrap.confidence", "confidence"},
      {"EvaluateOptions.summary.bootstrap.min_units", "min_units"},
      {"--dataset", "dataset"},
      {"--layout", "layout"},
      {"--frames", "frames"},
      {"--method", "methods"},
      {"--symmetric", "symmetric"},
      {"--duplicates", "duplicates"},
      {"--max-threshold", "max_threshold"},
      {"--bootstrap-unit", "bootstrap_unit"},
      {"--bootstrap-block", "bootstrap_block"},
      {"--bootstrap-seed", "bootstrap_seed"},
      {"--bootstrap", "bootstrap"},
      {"--confidence", "confidence"},
      {"--allow-missing", "allow_missing"},
      {"--threads", "threads"}};
  return names;
}

struct EvaluateArgs {
  std::string frames, layout, symmetric;
  double max_threshold = 0.1;
  std::string auc;
  bool by_scene = false;
  std::string duplicates, invalid_estimates;
  bool allow_missing = false, nearest_rotation = false;
  int threads = 0;
  int bootstrap = 1000;
  std::string bootstrap_unit;
  py::object bootstrap_block;  // frames (int) or "auto"
  int min_units = kDefaultMinUnits;
  double confidence = 0.95;
  py::int_ bootstrap_seed;
  std::vector<std::string> metrics;  // --metrics (bop19)
  double bop_image_width = 0.0;      // --bop-image-width
  double bop_vsd_delta = 0.0;        // --bop-vsd-delta
  std::string bop_dataset;           // --bop-dataset
  bool vsd = true;                   // not --bop-without-vsd
};

EvaluateRequest RequestFrom(const std::string& dataset, const py::object& methods,
                            const EvaluateArgs& a) {
  EvaluateRequest request;
  request.dataset = dataset;
  request.layout = a.layout;
  request.frames = a.frames;
  request.methods = MethodTexts(methods);
  request.symmetric = a.symmetric;
  request.options.summary.max_threshold = a.max_threshold;
  const std::optional<AucKind> kind = ParseAucKind(a.auc);
  if (!kind) throw InputError("auc: expected toolbox or exact-area, got '" + a.auc + "'");
  request.options.summary.auc_kind = *kind;
  request.options.summary.by_scene = a.by_scene;
  request.duplicates = a.duplicates;
  request.options.duplicate_policy = ParseDuplicatePolicy(a.duplicates);
  if (a.invalid_estimates != "count" && a.invalid_estimates != "error") {
    throw InputError("invalid_estimates: expected count or error, got '" + a.invalid_estimates +
                     "'");
  }
  request.invalid_estimates = a.invalid_estimates;
  request.options.invalid_is_error = a.invalid_estimates == "error";
  request.options.allow_missing = a.allow_missing;
  request.metrics = a.metrics;
  request.bop_image_width = a.bop_image_width;
  request.bop_vsd_delta = a.bop_vsd_delta;
  request.bop_dataset = a.bop_dataset;
  if (a.vsd && std::find(a.metrics.begin(), a.metrics.end(), "bop19") != a.metrics.end()) {
    // VSD reads depth PNGs through OpenCV: the reader comes from _posebench_vision (imported
    // now, as its other names are on first use), called without the GIL.
    const py::object capsule = py::module_::import("_posebench_vision").attr(kBopDepthCapsuleName);
    const BopDepthReaderFunction reader =
        *py::reinterpret_borrow<py::capsule>(capsule).get_pointer<BopDepthReaderFunction>();
    request.bop_depth = [reader](const std::string& root, const std::string& split,
                                 const FrameId& id, double depth_scale) {
      Bop19DepthImage image;
      std::string error;
      if (!reader(root, split, id.scene, id.frame, depth_scale, &image.mm, &image.width,
                  &image.height, &error)) {
        throw InputError(error);
      }
      return image;
    };
  }
  request.options.threads = ThreadsArg(a.threads);
  request.rotations = a.nearest_rotation ? RotationMode::kNearestRotation : RotationMode::kAsStored;
  BootstrapOptions& boot = request.options.summary.bootstrap;
  boot.resamples = a.bootstrap;
  const std::optional<BootstrapUnit> unit = ParseBootstrapUnit(a.bootstrap_unit);
  if (!unit) {
    throw InputError(fmt::format("bootstrap_unit: expected {}, got '{}'", BootstrapUnitChoices(),
                                 a.bootstrap_unit));
  }
  boot.unit = *unit;
  if (py::isinstance<py::str>(a.bootstrap_block) &&
      a.bootstrap_block.cast<std::string>() == "auto") {
    boot.auto_block = true;
  } else if (py::isinstance<py::int_>(a.bootstrap_block) &&
             !py::isinstance<py::bool_>(a.bootstrap_block)) {
    boot.block_frames = a.bootstrap_block.cast<int>();
  } else {
    throw InputError(
        fmt::format("bootstrap_block = {}: expected a whole number of frames or 'auto'",
                    py::repr(a.bootstrap_block).cast<std::string>()));
  }
  boot.min_units = a.min_units;
  boot.confidence = a.confidence;
  if (a.bootstrap_seed < py::int_(0) ||
      a.bootstrap_seed > py::int_(std::numeric_limits<uint64_t>::max())) {
    throw InputError(fmt::format("bootstrap_seed = {}: expected an integer in [0, 2**64)",
                                 py::repr(a.bootstrap_seed).cast<std::string>()));
  }
  boot.seed = a.bootstrap_seed.cast<uint64_t>();
  // The options' rules (EvaluateOptions::Check, BootstrapOptions::Check) under the Python names,
  // before any file is read.
  std::string error;
  if (!request.options.Check(&error)) throw InputError(WithPythonNames(error, EvaluateNames()));
  return request;
}

py::object Evaluate(const py::object& dataset_arg, const py::object& methods,
                    const EvaluateArgs& args) {
  const std::string dataset = StringArg(dataset_arg, "dataset");
  EvaluateRequest request = RequestFrom(dataset, methods, args);
  std::string call = fmt::format("posebench.evaluate(dataset='{}', methods=[", dataset);
  for (size_t i = 0; i < request.methods.size(); ++i) {
    call += fmt::format("{}'{}'", i ? ", " : "", request.methods[i]);
  }
  call += fmt::format("], frames='{}')", args.frames);
  ResultsFile results;
  try {
    py::gil_scoped_release release;
    results = RunEvaluation(request);
  } catch (const InputError& e) {
    throw InputError(WithPythonNames(e.what(), EvaluateNames()));
  } catch (const UsageError& e) {
    throw InputError(WithPythonNames(e.what(), EvaluateNames()));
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

std::optional<std::vector<std::string>> OptionalStrings(const py::object& value,
                                                        const std::string& name) {
  if (value.is_none()) return std::nullopt;
  return StringListArg(value, name);
}

std::optional<double> OptionalNumber(const py::object& value, const std::string& name) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value) ||
        py::hasattr(value, "__float__"))) {
    throw py::type_error(
        fmt::format("{}: expected a number or None, got {}", name,
                    py::str(value.get_type().attr("__name__")).cast<std::string>()));
  }
  return py::float_(value).cast<double>();
}

// compare_paired: the methods of one or more results (dicts or paths), by name.
}  // namespace

void BindResults(py::module_& m) {
  m.def(
      "evaluate",
      [](const py::object& dataset, const py::object& methods, const std::string& frames,
         const std::string& layout, const std::string& symmetric, double max_threshold,
         const std::string& auc, bool by_scene, const std::string& duplicates,
         const std::string& invalid_estimates, bool allow_missing, bool nearest_rotation,
         int threads, int bootstrap, const std::string& bootstrap_unit,
         const py::object& bootstrap_block, int min_units, double confidence,
         const py::int_& bootstrap_seed, const std::vector<std::string>& metrics,
         double bop_image_width, double bop_vsd_delta, bool vsd, const std::string& bop_dataset) {
        EvaluateArgs args;
        args.bop_dataset = bop_dataset;
        args.metrics = metrics;
        args.bop_image_width = bop_image_width;
        args.bop_vsd_delta = bop_vsd_delta;
        args.vsd = vsd;
        args.frames = frames;
        args.layout = layout;
        args.symmetric = symmetric;
        args.max_threshold = max_threshold;
        args.auc = auc;
        args.by_scene = by_scene;
        args.duplicates = duplicates;
        args.invalid_estimates = invalid_estimates;
        args.allow_missing = allow_missing;
        args.nearest_rotation = nearest_rotation;
        args.threads = threads;
        args.bootstrap = bootstrap;
        args.bootstrap_unit = bootstrap_unit;
        args.bootstrap_block = bootstrap_block;
        args.min_units = min_units;
        args.confidence = confidence;
        args.bootstrap_seed = bootstrap_seed;
        return Evaluate(dataset, methods, args);
      },
      py::arg("dataset"), py::arg("methods"), py::kw_only(), py::arg("frames") = "keyframes",
      py::arg("layout") = "auto", py::arg("symmetric") = "densefusion",
      py::arg("max_threshold") = 0.1, py::arg("auc") = "toolbox", py::arg("by_scene") = false,
      py::arg("duplicates") = "highest-score", py::arg("invalid_estimates") = "count",
      py::arg("allow_missing") = false, py::arg("nearest_rotation") = false, py::arg("threads") = 0,
      py::arg("bootstrap") = 1000, py::arg("bootstrap_unit") = "track",
      py::arg("bootstrap_block") = kDefaultBlockFrames, py::arg("min_units") = kDefaultMinUnits,
      py::arg("confidence") = 0.95, py::arg("bootstrap_seed") = 1,
      py::arg("metrics") = std::vector<std::string>{}, py::arg("bop_image_width") = 0.0,
      py::arg("bop_vsd_delta") = 0.0, py::arg("vsd") = true, py::arg("bop_dataset") = "",
      "posebench evaluate from Python: methods {NAME: 'FORMAT:PATH[:OPTION]'} (or a list of "
      "'NAME=FORMAT:PATH[:OPTION]'), the other arguments as evaluate's options "
      "(docs/evaluate.md); bootstrap (resamples, 0: no intervals), bootstrap_unit (track, "
      "block, sequence, frame, instance), bootstrap_block (frames or 'auto'), min_units, "
      "confidence, bootstrap_seed as --bootstrap, --bootstrap-unit, --bootstrap-block, "
      "--min-units, --confidence, --bootstrap-seed (every row's 'units' says how many units its "
      "interval rests on) "
      "(docs/statistics.md); metrics=['bop19'], bop_dataset, bop_image_width, bop_vsd_delta as "
      "--metrics, --bop-dataset, --bop-image-width, --bop-vsd-delta (VSD reads the depth images "
      "through "
      "_posebench_vision), vsd=False as --bop-without-vsd. Returns the results file's content "
      "(docs/results-format.md) as "
      "dicts and lists; infinite errors are None.");
  m.def(
      "load_results",
      [](const py::object& path) {
        std::string source;
        return ResultsToPython(ResultsFrom(py::str(StringArg(path, "path")), "path", &source));
      },
      py::arg("path"),
      "A results file (PATH, NAME=PATH or PATH:OLD=NEW renames), checked as the CLI reads it.");
  m.def(
      "gate",
      [](const py::object& baseline, const py::object& current, const py::object& config,
         const py::object& metrics, const py::object& methods, const py::object& objects,
         const py::object& max_drop, const py::object& per_object_max_drop,
         const py::object& bop_max_drop, const py::object& bop_per_object_max_drop,
         const py::object& floors, bool exact, bool allow_count_change, bool allow_symmetric_change,
         bool require_significance, bool min_detectable, const py::object& correction,
         const py::object& warn_improvement, const py::object& warn_near_limit) {
        using Strings = std::vector<std::string>;
        GateOverrides o;
        if (!metrics.is_none()) {
          o.metrics = ParseGateMetricList(StringListArg(metrics, "metrics"), "metrics");
        }
        o.methods = OptionalStrings(methods, "methods");
        o.objects = OptionalStrings(objects, "objects");
        o.max_drop = OptionalNumber(max_drop, "max_drop");
        o.per_object_max_drop = OptionalNumber(per_object_max_drop, "per_object_max_drop");
        o.bop_max_drop = OptionalNumber(bop_max_drop, "bop_max_drop");
        o.bop_per_object_max_drop =
            OptionalNumber(bop_per_object_max_drop, "bop_per_object_max_drop");
        o.warn_improvement = OptionalNumber(warn_improvement, "warn_improvement");
        o.warn_near_limit = OptionalNumber(warn_near_limit, "warn_near_limit");
        o.floors = OptionalStrings(floors, "floors").value_or(Strings{});
        o.exact = exact;
        o.allow_count_change = allow_count_change;
        o.allow_symmetric_change = allow_symmetric_change;
        o.require_significance = require_significance;
        o.min_detectable = min_detectable;
        if (!correction.is_none()) {
          if (!py::isinstance<py::str>(correction)) {
            throw py::type_error("correction: expected a str ('holm', 'bonferroni' or 'none')");
          }
          const std::string name = correction.cast<std::string>();
          o.correction = ParsePCorrection(name);
          if (!o.correction) {
            throw py::value_error("correction='" + name +
                                  "': expected 'holm', 'bonferroni' or 'none'");
          }
        }
        GateOptions options;
        try {
          options = GateOptionsFrom(config, o);
        } catch (const UsageError& e) {
          throw InputError(WithPythonNames(e.what(), {{"--floor", "floors"}}));
        }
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
      py::arg("per_object_max_drop") = py::none(), py::arg("bop_max_drop") = py::none(),
      py::arg("bop_per_object_max_drop") = py::none(), py::arg("floors") = py::none(),
      py::arg("exact") = false, py::arg("allow_count_change") = false,
      py::arg("allow_symmetric_change") = false, py::arg("require_significance") = false,
      py::arg("min_detectable") = false, py::arg("correction") = py::none(),
      py::arg("warn_improvement") = py::none(), py::arg("warn_near_limit") = py::none(),
      "posebench gate from Python (docs/ci-gates.md): baseline and current are results dicts "
      "or paths; config a gate config path or dict; the others as the CLI's flags (limits in "
      "points; metrics may name the BOP19 ARs ar, ar_vsd, ar_mssd, ar_mspd; bop_max_drop and "
      "bop_per_object_max_drop as --bop-max-drop and --bop-per-object-max-drop). Returns the "
      "verdict (schema posebench.gate/1) plus 'passed' (bool) and "
      "'failing' (the failing checks).");
}

}  // namespace posebench::python
