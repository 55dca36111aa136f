#include "python/inputs.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "core/error.h"
#include "core/parallel.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

std::string TypeName(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
}

}  // namespace

py::array FloatArrayArg(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::array>(value)) {
    auto array = py::reinterpret_borrow<py::array>(value);
    if (array.dtype().is(py::dtype::of<float>()) || array.dtype().is(py::dtype::of<double>())) {
      return array;  // read in place, never copied
    }
  }
  const py::module_ numpy = py::module_::import("numpy");
  py::array array;
  try {
    array = numpy.attr("asarray")(value);
  } catch (py::error_already_set& e) {
    throw py::type_error(
        fmt::format("{}: expected an array of numbers (what numpy.asarray takes), "
                    "got {} ({})",
                    name, TypeName(value), e.what()));
  }
  if (array.dtype().is(py::dtype::of<float>()) || array.dtype().is(py::dtype::of<double>())) {
    return array;
  }
  // Other floats (float16, longdouble, another byte order), integers and bools: as float64.
  const char kind = array.dtype().kind();
  if (kind == 'f' || kind == 'i' || kind == 'u' || kind == 'b') {
    return numpy.attr("asarray")(array, py::arg("dtype") = numpy.attr("float64"));
  }
  throw py::type_error(fmt::format(
      "{}: expected an array of numbers (float32 or float64; int and bool are converted), got {} "
      "of dtype {}",
      name, TypeName(value), py::str(array.dtype()).cast<std::string>()));
}

std::string StringArg(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bytes>(value)) {
    return py::reinterpret_borrow<py::bytes>(value).attr("decode")("utf-8").cast<std::string>();
  }
  if (py::hasattr(value, "__fspath__")) return StringArg(value.attr("__fspath__")(), name);
  throw py::type_error(fmt::format("{}: expected a str, got {}", name, TypeName(value)));
}

std::vector<std::string> StringListArg(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value)) {
    return {StringArg(value, name)};
  }
  if (!py::isinstance<py::iterable>(value)) {
    throw py::type_error(
        fmt::format("{}: expected a str or a list of str, got {}", name, TypeName(value)));
  }
  std::vector<std::string> out;
  for (const py::handle item : value) {
    if (!py::isinstance<py::str>(item) && !py::isinstance<py::bytes>(item)) {
      throw py::type_error(
          fmt::format("{}: expected a str or a list of str, got item {} of type {}", name,
                      out.size(), TypeName(item)));
    }
    out.push_back(StringArg(item, name));
  }
  return out;
}

int ThreadsArg(int threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw InputError(
        fmt::format("threads = {}: expected 0 (every core) or a thread count in [1, {}]", threads,
                    kMaxThreads));
  }
  return threads;
}

std::string WithPythonNames(const std::string& message,
                            const std::vector<std::pair<std::string, std::string>>& names) {
  std::vector<std::pair<std::string, std::string>> sorted = names;
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.first.size() > b.first.size();  // "--bootstrap-seed" before "--bootstrap"
  });
  std::string out;
  size_t i = 0;
  while (i < message.size()) {
    bool replaced = false;
    if (i == 0 || !IsNameChar(message[i - 1])) {
      for (const auto& [from, to] : sorted) {
        const size_t end = i + from.size();
        if (message.compare(i, from.size(), from) != 0) continue;
        if (end < message.size() && IsNameChar(message[end]) && message[end] != '.') continue;
        out += to;
        i = end;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += message[i++];
  }
  return out;
}

}  // namespace posebench::python
