// The extension module _posebench_vision: posebench.synth, predictors and predict
// (vision_bindings.cc), loaded by `posebench` on their first use (module.cc). Its errors are
// posebench.InputError, as the rest of the module's.
#include <exception>

#include <pybind11/pybind11.h>

#include "core/error.h"
#include "python/bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_posebench_vision, m) {
  m.doc() = "posebench's synthetic dataset and predictors (use them as posebench.synth, ...)";
  // posebench.InputError itself (a ValueError), so `except posebench.InputError` catches these.
  static py::object input_error = py::module_::import("posebench").attr("InputError");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const posebench::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const posebench::UsageError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });
  posebench::python::BindVision(m);
}
