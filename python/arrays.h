// Numpy arrays read in place (no copy, any strides, float32 or float64) and batches of poses
// over them. A view holds raw pointers: make it with the GIL held, keep the array alive, and read
// it with the GIL released.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/rigid3.h"

namespace posebench::python {

struct ArrayView {
  const char* data = nullptr;
  std::array<pybind11::ssize_t, 3> strides{};
  std::array<pybind11::ssize_t, 3> shape{};
  int ndim = 0;
  bool is_float32 = false;

  double At(pybind11::ssize_t i, pybind11::ssize_t j = 0, pybind11::ssize_t k = 0) const {
    const char* p = data + i * strides[0] + j * strides[1] + k * strides[2];
    return is_float32 ? static_cast<double>(*reinterpret_cast<const float*>(p))
                      : *reinterpret_cast<const double*>(p);
  }
};

// InputError "NAME: expected a float32 or float64 array of shape SHAPE, got ..." unless `array` is
// float32 or float64 with at most 3 dimensions.
ArrayView ViewFloatArray(const pybind11::array& array, const std::string& name,
                         const std::string& expected_shape);

// Poses of a batch: rotations (B,3,3) or w-first quaternions (B,4), translations (B,3) in metres.
class PoseBatch {
 public:
  // InputError naming the argument and the expected shape; `size` (when >= 0) is the batch size
  // the other arguments have.
  PoseBatch(const pybind11::array& rotation, const pybind11::array& translation,
            const std::string& rotation_name, const std::string& translation_name,
            pybind11::ssize_t size = -1);
  // Rotations alone (translations zero).
  PoseBatch(const pybind11::array& rotation, const std::string& rotation_name,
            pybind11::ssize_t size = -1);
  pybind11::ssize_t size() const { return size_; }
  // Rotation matrices are used as stored (a non-rotation beyond kRotationTolerance is a defect),
  // quaternions normalised (a zero one is a defect), as evaluate reads files.
  PoseOrDefect Pose(pybind11::ssize_t i) const;
  Eigen::Vector3d Translation(pybind11::ssize_t i) const;

 private:
  ArrayView rotation_;
  ArrayView translation_;
  bool has_translation_ = false;
  bool quaternion_ = false;
  pybind11::ssize_t size_ = 0;
};

// A (B,) float64 array filled by the caller.
pybind11::array_t<double> NewVector(pybind11::ssize_t size);

}  // namespace posebench::python
