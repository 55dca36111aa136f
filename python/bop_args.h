// Arguments of the BOP bindings (bop_bindings.cc, renderer_bindings.cc) from numpy arrays, each
// InputError naming the argument and what was expected.
#pragma once

#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include "core/rigid3.h"
#include "metrics/depth_render.h"

namespace posebench::python {

using FloatImage = pybind11::array_t<float, pybind11::array::c_style | pybind11::array::forcecast>;

// A (H,W) depth image, converted to float32 C order when it is not already.
FloatImage DepthArg(const pybind11::object& value, const char* name);
DepthImageView View(const FloatImage& image);

// A (3,3) rotation `r_name` and a translation `t_name` of 3 numbers ((3,), (3,1), ...).
Rigid3 PoseArg(const pybind11::object& r_obj, const pybind11::object& t_obj,
               const char* r_name = "R", const char* t_name = "t");

struct MeshArrays {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

// vertices (N,3) with N >= 1, faces (M,3) of 0-based indices into them.
MeshArrays MeshArg(const pybind11::object& vertices_obj, const pybind11::object& faces_obj);

// width, height in [1, 16384].
void CheckImageSize(int width, int height);

}  // namespace posebench::python
