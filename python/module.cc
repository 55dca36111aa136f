// The Python module `posebench` (docs/python.md). posebench::InputError and UsageError (the
// CLI's exit code 2) become posebench.InputError, a ValueError, with the CLI's message.
#include <exception>
#include <string>

#include <pybind11/pybind11.h>

#include "core/error.h"
#include "core/version.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace posebench::python {

namespace {

// The names the extension _posebench_vision (vision_bindings.cc) holds: it links OpenCV, the
// synthetic dataset and the predictors, ~100 ms of shared libraries to load, so `import
// posebench` leaves it until one of them is first used (PEP 562 module __getattr__).
constexpr const char* kVisionNames[] = {"synth", "predictors", "predict"};

py::object VisionAttribute(py::module_ self, const std::string& name) {
  for (const char* vision : kVisionNames) {
    if (name != vision) continue;
    py::object value = py::module_::import("_posebench_vision").attr(vision);
    self.attr(vision) = value;  // later uses find it without __getattr__
    return value;
  }
  throw py::attribute_error("module 'posebench' has no attribute '" + name + "'");
}

}  // namespace

}  // namespace posebench::python

PYBIND11_MODULE(posebench, m) {
  m.doc() =
      "posebench: exact evaluation of 6D object pose estimation (YCB-Video toolbox and "
      "bop_toolkit conventions) from Python; docs/python.md";
  m.attr("__version__") = posebench::kVersion;
  static py::exception<posebench::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input (a file, a field, an array's shape or dtype): the CLI's message, which names "
      "the file and the line or field and what was expected. Subclasses ValueError.";
  posebench::python::TranslateErrorsTo(input_error);
  posebench::python::BindMetrics(m);
  posebench::python::BindBop(m);
  posebench::python::BindRenderer(m);
  posebench::python::BindResults(m);
  posebench::python::BindPaired(m);
  posebench::python::BindData(m);
  m.def(
      "__getattr__",
      [m](const std::string& name) { return posebench::python::VisionAttribute(m, name); },
      py::arg("name"));
  m.def("__dir__", [m]() {
    py::list names = py::module_::import("builtins").attr("list")(m.attr("__dict__"));
    for (const char* vision : posebench::python::kVisionNames) {
      if (!m.attr("__dict__").contains(vision)) names.append(vision);
    }
    return names;
  });
}
