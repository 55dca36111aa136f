// The parts of the Python module `posebench` (docs/python.md), one Bind* function per file.
// Everything computed here is done by the library functions the CLI uses (metrics/, eval/,
// gate/, synth/, baselines/); this folder only converts arguments and results.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include "core/camera.h"
#include "eval/results.h"

namespace posebench::python {

void BindMetrics(pybind11::module_& m);  // metrics_bindings.cc: Models, errors, AUC
void BindResults(pybind11::module_& m);  // results_bindings.cc: evaluate, load_results, gate
void BindPaired(pybind11::module_& m);   // paired_bindings.cc: compare_paired
void BindData(pybind11::module_& m);     // data_bindings.cc: Dataset
// bop_bindings.cc: render_depth, vsd (BOP19 VSD on depth images)
void BindBop(pybind11::module_& m);
// renderer_bindings.cc: Renderer, vsd_poses (bop_toolkit's renderer and pose_error.vsd)
void BindRenderer(pybind11::module_& m);
// vision_bindings.cc: synth, predictors, predict (the extension _posebench_vision)
void BindVision(pybind11::module_& m);

// A results file's content (a dict, as evaluate returns) or a path (PATH, NAME=PATH or
// PATH:OLD=NEW as the CLI's --baseline / --current take); `source` gets the path or `what`
// (results_bindings.cc).
ResultsFile ResultsFrom(const pybind11::handle& value, const std::string& what,
                        std::string* source);

// A (3,3) camera matrix argument `K` (metrics_bindings.cc); InputError naming K otherwise.
Intrinsics IntrinsicsFrom(const pybind11::object& k_arg);

// posebench::InputError and UsageError (the CLI's exit code 2) raised from this extension module
// become `exception_type` (posebench.InputError) with the CLI's message. Once per module.
void TranslateErrorsTo(pybind11::object exception_type);

// JSON text to Python objects and back, through Python's json module: generic, so every field
// of a results file (new ones included) flows through unchanged. PythonToJson raises
// posebench.InputError naming `what` for a value JSON cannot hold (NaN, inf, a non-string key).
pybind11::object JsonToPython(const std::string& text);
std::string PythonToJson(const pybind11::handle& value, const std::string& what);

}  // namespace posebench::python
