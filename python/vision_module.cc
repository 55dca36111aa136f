// The extension module _posebench_vision: posebench.synth, predictors and predict
// (vision_bindings.cc), loaded by `posebench` on their first use (module.cc). Its errors are
// posebench.InputError, as the rest of the module's.
#include <pybind11/pybind11.h>

#include "python/bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_posebench_vision, m) {
  m.doc() = "posebench's synthetic dataset and predictors (use them as posebench.synth, ...)";
  // posebench.InputError itself (a ValueError), so `except posebench.InputError` catches these.
  posebench::python::TranslateErrorsTo(py::module_::import("posebench").attr("InputError"));
  posebench::python::BindVision(m);
}
