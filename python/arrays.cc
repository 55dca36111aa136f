#include "python/arrays.h"

#include <fmt/format.h>

#include "core/error.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

std::string ShapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    text += (d ? "," : "") + std::to_string(array.shape(d));
  }
  return text + (array.ndim() == 1 ? ",)" : ")");
}

[[noreturn]] void ShapeError(const std::string& name, const std::string& expected,
                             const py::array& array) {
  throw InputError(fmt::format("{}: expected an array of shape {}, got shape {}", name, expected,
                               ShapeText(array)));
}

void CheckSize(const std::string& name, const std::string& expected, const py::array& array,
               py::ssize_t size) {
  if (size >= 0 && array.shape(0) != size) {
    throw InputError(
        fmt::format("{}: expected an array of shape {} with B = {} (the batch size "
                    "of the other arguments), got shape {}",
                    name, expected, size, ShapeText(array)));
  }
}

}  // namespace

ArrayView ViewFloatArray(const py::array& array, const std::string& name,
                         const std::string& expected_shape) {
  const bool f32 = array.dtype().is(py::dtype::of<float>());
  if (!f32 && !array.dtype().is(py::dtype::of<double>())) {
    throw InputError(
        fmt::format("{}: expected a float32 or float64 array of shape {}, got dtype {}", name,
                    expected_shape, py::str(array.dtype()).cast<std::string>()));
  }
  if (array.ndim() > 3) ShapeError(name, expected_shape, array);
  ArrayView view;
  view.data = static_cast<const char*>(array.data());
  view.ndim = static_cast<int>(array.ndim());
  view.is_float32 = f32;
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    view.shape[d] = array.shape(d);
    view.strides[d] = array.strides(d);
  }
  return view;
}

PoseBatch::PoseBatch(const py::array& rotation, const std::string& rotation_name,
                     py::ssize_t size) {
  const std::string expected = "(B,3,3) or (B,4) (w-first quaternions)";
  rotation_ = ViewFloatArray(rotation, rotation_name, expected);
  if (rotation.ndim() == 3 && rotation.shape(1) == 3 && rotation.shape(2) == 3) {
    quaternion_ = false;
  } else if (rotation.ndim() == 2 && rotation.shape(1) == 4) {
    quaternion_ = true;
  } else {
    ShapeError(rotation_name, expected, rotation);
  }
  CheckSize(rotation_name, expected, rotation, size);
  size_ = rotation.shape(0);
}

PoseBatch::PoseBatch(const py::array& rotation, const py::array& translation,
                     const std::string& rotation_name, const std::string& translation_name,
                     py::ssize_t size)
    : PoseBatch(rotation, rotation_name, size) {
  translation_ = ViewFloatArray(translation, translation_name, "(B,3)");
  if (translation.ndim() != 2 || translation.shape(1) != 3) {
    ShapeError(translation_name, "(B,3)", translation);
  }
  CheckSize(translation_name, "(B,3)", translation, size_);
  has_translation_ = true;
}

Eigen::Vector3d PoseBatch::Translation(py::ssize_t i) const {
  if (!has_translation_) return Eigen::Vector3d::Zero();
  return {translation_.At(i, 0), translation_.At(i, 1), translation_.At(i, 2)};
}

PoseOrDefect PoseBatch::Pose(py::ssize_t i) const {
  if (quaternion_) {
    return Rigid3FromQuaternion(
        {rotation_.At(i, 0), rotation_.At(i, 1), rotation_.At(i, 2), rotation_.At(i, 3)},
        Translation(i));
  }
  Eigen::Matrix3d r;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) r(a, b) = rotation_.At(i, a, b);
  }
  return Rigid3FromMatrix(r, Translation(i));
}

py::array_t<double> NewVector(py::ssize_t size) { return py::array_t<double>(size); }

}  // namespace posebench::python
