// The Python module `posebench` (docs/python.md). posebench::InputError and UsageError (the
// CLI's exit code 2) become posebench.InputError, a ValueError, with the CLI's message.
#include <exception>

#include <pybind11/pybind11.h>

#include "core/error.h"
#include "core/version.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace posebench::python {

py::object JsonToPython(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

std::string PythonToJson(const py::handle& value, const std::string& what) {
  try {
    return py::module_::import("json")
        .attr("dumps")(value, py::arg("allow_nan") = false)
        .cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw InputError(what + ": not representable as JSON (" + e.what() + ")");
  }
}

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
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const posebench::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const posebench::UsageError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });
  posebench::python::BindMetrics(m);
  posebench::python::BindResults(m);
  posebench::python::BindData(m);
}
