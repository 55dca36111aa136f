// What Python users pass, converted as numpy and Python convert it: array-likes (lists, int
// arrays, objects with __array__ such as CPU torch tensors) through numpy.asarray, a str where a
// list of str is expected, bytes as UTF-8. Errors name the Python parameter: TypeError for a
// value of the wrong kind, posebench.InputError (a ValueError) for a value out of range.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace posebench::python {

// A float32 or float64 array as given (read in place), else numpy.asarray(value) with integer and
// bool dtypes (and float16, longdouble, a non-native byte order) converted to float64. TypeError
// naming `name` for what numpy cannot make an array of numbers (strings, objects, complex).
pybind11::array FloatArrayArg(const pybind11::handle& value, const std::string& name);

// One str (or bytes, UTF-8) as a list of one; else an iterable of str or bytes. TypeError naming
// `name` otherwise (an int item, a non-iterable).
std::vector<std::string> StringListArg(const pybind11::handle& value, const std::string& name);

// A str, bytes (UTF-8) or os.PathLike as a string; TypeError naming `name` otherwise.
std::string StringArg(const pybind11::handle& value, const std::string& name);

// InputError "threads = -1: expected 0 (every core) or a count in [1, 4096]" outside [0,
// kMaxThreads].
int ThreadsArg(int threads);

// `message` with the library's option names (an options struct's field path, a CLI flag) as
// the Python parameters: each pair (library name, Python name) replaces the library name where it
// starts the message or follows "EvaluateOptions." and the like.
std::string WithPythonNames(const std::string& message,
                            const std::vector<std::pair<std::string, std::string>>& names);

}  // namespace posebench::python
