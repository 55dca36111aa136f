// JSON text to Python objects and back (python/bindings.h), for both extension modules.
#include <string>

#include <pybind11/pybind11.h>

#include "core/error.h"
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
