// posebench.render_depth and posebench.vsd: the two halves of bop_toolkit's pose_error.vsd
// (its renderer's depth image, then the formula on depth images), on numpy arrays
// (docs/python.md). metrics/depth_render.h and metrics/vsd.h compute them, as evaluate
// --metrics bop19 does.
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "metrics/depth_render.h"
#include "metrics/vsd.h"
#include "python/bindings.h"
#include "python/bop_args.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

}  // namespace

FloatImage DepthArg(const py::object& value, const char* name) {
  FloatImage image(value);
  if (image.ndim() != 2 || image.shape(0) < 1 || image.shape(1) < 1) {
    throw InputError(fmt::format("{}: expected a depth image of shape (H,W)", name));
  }
  return image;
}

DepthImageView View(const FloatImage& image) {
  return {image.data(), static_cast<int>(image.shape(1)), static_cast<int>(image.shape(0))};
}

Rigid3 PoseArg(const py::object& r_obj, const py::object& t_obj, const char* r_name,
               const char* t_name) {
  const DoubleArray r(r_obj);
  const DoubleArray t(t_obj);
  if (r.ndim() != 2 || r.shape(0) != 3 || r.shape(1) != 3) {
    throw InputError(fmt::format("{}: expected a (3,3) rotation matrix", r_name));
  }
  if (t.size() != 3) throw InputError(fmt::format("{}: expected 3 numbers", t_name));
  Rigid3 pose;
  for (int i = 0; i < 9; ++i) pose.rotation(i / 3, i % 3) = r.data()[i];
  for (int i = 0; i < 3; ++i) pose.translation[i] = t.data()[i];
  return pose;
}

MeshArrays MeshArg(const py::object& vertices_obj, const py::object& faces_obj) {
  const DoubleArray v(vertices_obj);
  if (v.ndim() != 2 || v.shape(1) != 3 || v.shape(0) < 1) {
    throw InputError("vertices: expected an array of shape (N,3) with N >= 1");
  }
  const py::array_t<int64_t, py::array::c_style | py::array::forcecast> f(faces_obj);
  if (f.ndim() != 2 || f.shape(1) != 3) {
    throw InputError("faces: expected an array of shape (M,3) of vertex indices");
  }
  MeshArrays mesh;
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    mesh.vertices.emplace_back(v.at(i, 0), v.at(i, 1), v.at(i, 2));
  }
  for (py::ssize_t i = 0; i < f.shape(0); ++i) {
    Eigen::Vector3i face;
    for (int c = 0; c < 3; ++c) {
      const int64_t index = f.at(i, c);
      if (index < 0 || index >= v.shape(0)) {
        throw InputError(fmt::format("faces[{}]: expected vertex indices in [0, {}), got {}", i,
                                     v.shape(0), index));
      }
      face[c] = static_cast<int>(index);
    }
    mesh.faces.push_back(face);
  }
  return mesh;
}

void CheckImageSize(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw InputError(fmt::format("width, height: expected image sizes in [1, 16384], got {} x {}",
                                 width, height));
  }
}

void BindBop(py::module_& m) {
  m.def(
      "closed_surface_orientation",
      [](const py::object& vertices_obj, const py::object& faces_obj) {
        const MeshArrays mesh = MeshArg(vertices_obj, faces_obj);
        py::gil_scoped_release release;
        return ClosedSurfaceOrientation(mesh.vertices, mesh.faces);
      },
      py::arg("vertices"), py::arg("faces"),
      "+1 or -1 when the mesh is a closed surface, every connected part oriented alike (+1: faces "
      "counter-clockwise seen from outside), else 0: pass it once computed as render_depth's "
      "closed_surface to skip the faces turned away (faster; the same image unless the surface "
      "intersects itself).");
  m.def(
      "render_depth",
      [](const py::object& vertices_obj, const py::object& faces_obj, const py::object& r,
         const py::object& t, const py::object& k, int width, int height, int closed_surface) {
        const MeshArrays mesh = MeshArg(vertices_obj, faces_obj);
        CheckImageSize(width, height);
        if (closed_surface < -1 || closed_surface > 1) {
          throw InputError(fmt::format(
              "closed_surface: expected -1, 0 or 1 (closed_surface_orientation), got {}",
              closed_surface));
        }
        const Rigid3 pose = PoseArg(r, t);
        const Intrinsics intrinsics = IntrinsicsFrom(k);
        DepthRenderer renderer(width, height);
        {
          py::gil_scoped_release release;
          renderer.Render(mesh.vertices, mesh.faces, pose, intrinsics, 1.0, closed_surface);
        }
        FloatImage out({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width)});
        std::copy(renderer.depth().begin(), renderer.depth().end(), out.mutable_data());
        return out;
      },
      py::arg("vertices"), py::arg("faces"), py::arg("R"), py::arg("t"), py::arg("K"),
      py::arg("width"), py::arg("height"), py::kw_only(), py::arg("closed_surface") = 0,
      "The depth image (H,W) float32 of a mesh placed by R, t, seen by K, as bop_toolkit's "
      "renderers draw it (pixel (x, y) samples the image point (x + 0.5, y + 0.5); the camera z "
      "of the nearest surface, in the unit of vertices and t; 0 where no surface). vertices (N,3), "
      "faces (M,3) 0-based. closed_surface: closed_surface_orientation(vertices, faces), computed "
      "once per mesh, skips the faces turned away (0: draw every face).");
  m.def(
      "vsd",
      [](const py::object& depth_est, const py::object& depth_gt, const py::object& depth_test,
         const py::object& k, double delta, const std::vector<double>& taus, double diameter,
         bool normalized_by_diameter) {
        const FloatImage est = DepthArg(depth_est, "depth_est");
        const FloatImage gt = DepthArg(depth_gt, "depth_gt");
        const FloatImage test = DepthArg(depth_test, "depth_test");
        if (est.shape(0) != gt.shape(0) || est.shape(1) != gt.shape(1) ||
            est.shape(0) != test.shape(0) || est.shape(1) != test.shape(1)) {
          throw InputError(fmt::format(
              "depth_est, depth_gt, depth_test: expected one size, got {}x{}, {}x{} and {}x{}",
              est.shape(0), est.shape(1), gt.shape(0), gt.shape(1), test.shape(0), test.shape(1)));
        }
        if (!(delta >= 0.0)) throw InputError(fmt::format("delta: expected >= 0, got {}", delta));
        if (normalized_by_diameter && !(diameter > 0.0)) {
          throw InputError(fmt::format("diameter: expected > 0, got {}", diameter));
        }
        VsdParams params;
        params.delta = delta;
        if (!taus.empty()) params.taus = taus;
        params.diameter = diameter;
        params.normalized_by_diameter = normalized_by_diameter;
        const Intrinsics intrinsics = IntrinsicsFrom(k);
        py::gil_scoped_release release;
        return VsdErrors(View(est), View(gt), View(test), intrinsics, params);
      },
      py::arg("depth_est"), py::arg("depth_gt"), py::arg("depth_test"), py::arg("K"),
      py::arg("delta") = 15.0, py::arg("taus") = std::vector<double>{}, py::arg("diameter") = 0.0,
      py::arg("normalized_by_diameter") = true,
      "BOP19 VSD (bop_toolkit pose_error.vsd, cost 'step', visibility 'bop19') on depth images: "
      "depth_est, depth_gt the model rendered at the estimated and the ground-truth pose "
      "(render_depth), depth_test the test image's depth, all (H,W) in one unit (bop_toolkit: "
      "mm); delta in that unit (15 mm for ycbv); taus (default eval_calc_errors.py's 0.05 ... "
      "0.5); diameter in that unit when normalized_by_diameter. Returns one error per tau.");
}

}  // namespace posebench::python
