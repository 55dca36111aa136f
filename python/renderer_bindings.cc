// posebench.Renderer and posebench.vsd_poses: bop_toolkit's renderer interface
// (bop_toolkit_lib/rendering/renderer.py: add_object, remove_object, render_object returning
// {"depth": ...}) and pose_error.vsd(R_est, t_est, R_gt, t_gt, depth_test, K, delta, taus,
// normalized_by_diameter, diameter, renderer, obj_id, cost_type) with its argument order, so
// that code written for bop_toolkit swaps the renderer and the call (docs/python.md).
// The images are metrics/depth_render.h's DepthRenderer (render_depth's), the errors
// metrics/vsd.h's VsdErrors (vsd's) over the union of the two renders' bounds. The Renderer keeps
// two DepthRenderers and what each shows: vsd_poses draws a pose only when it differs from the
// one its buffer holds (an estimate scored against the same ground truth as the call before
// reuses that render), as VsdCalculator does in evaluate. VsdCalculator itself does not fit: it
// takes metres and renders millimetres (depth scale 1000), and it skips the renders when the
// bounding-sphere projections do not overlap (eval_calc_errors.py's shortcut, not
// pose_error.vsd's).
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "loaders/models/mesh.h"
#include "metrics/depth_render.h"
#include "metrics/vsd.h"
#include "python/bindings.h"
#include "python/bop_args.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

class Renderer {
 public:
  Renderer(int width, int height) : width_(width), height_(height) {
    CheckImageSize(width, height);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int64_t renders_drawn() const { return drawn_; }
  int64_t renders_reused() const { return reused_; }

  // Replaces any model of that id (the renders showing the old one are forgotten).
  // `skip_back_faces`: its ClosedSurfaceOrientation, else 0 (every face drawn).
  void AddObject(int obj_id, MeshArrays mesh, bool skip_back_faces) {
    auto object = std::make_shared<Object>();
    object->mesh = std::move(mesh);
    py::gil_scoped_release release;
    object->closed_surface =
        skip_back_faces ? ClosedSurfaceOrientation(object->mesh.vertices, object->mesh.faces) : 0;
    const std::lock_guard<std::mutex> lock(mutex_);
    object->generation = ++generations_;
    objects_[obj_id] = std::move(object);
  }

  void RemoveObject(int obj_id) {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (objects_.erase(obj_id) == 0) throw InputError(UnknownObject(obj_id));
  }

  int ClosedSurface(int obj_id) const {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    return Find(obj_id).closed_surface;
  }

  // The depth image of render_depth(vertices, faces, R, t, K, width, height,
  // closed_surface=ClosedSurface(obj_id)), copied into `out`.
  void RenderObject(int obj_id, const Rigid3& pose, const Intrinsics& intrinsics, float* out) {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    const Object& object = Find(obj_id);
    RenderOrReuse(est_, {object.generation, pose, intrinsics}, object);
    std::copy(est_.renderer->depth().begin(), est_.renderer->depth().end(), out);
  }

  std::vector<double> Vsd(int obj_id, const Rigid3& est, const Rigid3& gt, DepthImageView test,
                          const Intrinsics& intrinsics, const VsdParams& params) {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    const Object& object = Find(obj_id);
    PixelRect region = RenderOrReuse(est_, {object.generation, est, intrinsics}, object);
    region.Add(RenderOrReuse(gt_, {object.generation, gt, intrinsics}, object));
    // Both renders empty: the union of the visibility masks is empty (VsdErrors' 1 per tau, here
    // without its pass over the images that an empty region asks for).
    if (region.empty()) return std::vector<double>(params.taus.size(), 1.0);
    return VsdErrors(est_.renderer->view(), gt_.renderer->view(), test, intrinsics, params, region);
  }

 private:
  struct Object {
    MeshArrays mesh;
    int closed_surface = 0;
    int64_t generation = 0;  // which add_object put it there: a render key names it
  };
  // What a buffer shows: that model at that pose (bit for bit), seen by those intrinsics.
  struct Key {
    int64_t generation;
    Rigid3 pose;
    Intrinsics intrinsics;
    bool operator==(const Key& o) const {
      return generation == o.generation && pose.rotation == o.pose.rotation &&
             pose.translation == o.pose.translation && intrinsics.fx == o.intrinsics.fx &&
             intrinsics.fy == o.intrinsics.fy && intrinsics.cx == o.intrinsics.cx &&
             intrinsics.cy == o.intrinsics.cy;
    }
  };
  struct Buffer {
    std::optional<DepthRenderer> renderer;  // made on first use, then kept
    std::optional<Key> key;
  };

  std::string UnknownObject(int obj_id) const {
    std::string known;
    for (const auto& [id, object] : objects_)
      known += (known.empty() ? "" : ", ") + std::to_string(id);
    return fmt::format("obj_id: unknown object {} (expected one added by add_object: {})", obj_id,
                       known.empty() ? "none yet" : known);
  }

  const Object& Find(int obj_id) const {
    const auto it = objects_.find(obj_id);
    if (it == objects_.end()) throw InputError(UnknownObject(obj_id));
    return *it->second;
  }

  const PixelRect& RenderOrReuse(Buffer& buffer, const Key& want, const Object& object) {
    if (!buffer.renderer) buffer.renderer.emplace(width_, height_);
    if (buffer.key && *buffer.key == want) {
      ++reused_;
      return buffer.renderer->bounds();
    }
    buffer.key.reset();  // a render that throws leaves no key behind
    const PixelRect& bounds =
        buffer.renderer->Render(object.mesh.vertices, object.mesh.faces, want.pose, want.intrinsics,
                                1.0, object.closed_surface);
    buffer.key = want;
    ++drawn_;
    return bounds;
  }

  const int width_, height_;
  // One call at a time (the GIL is released while rendering): the buffers and the objects.
  mutable std::mutex mutex_;
  std::map<int, std::shared_ptr<const Object>> objects_;
  int64_t generations_ = 0;
  Buffer est_, gt_;  // render_object draws into est_
  int64_t drawn_ = 0, reused_ = 0;
};

Intrinsics FocalArgs(double fx, double fy, double cx, double cy) {
  const Intrinsics intrinsics{fx, fy, cx, cy};
  if (!intrinsics.IsValid()) {
    throw InputError(
        fmt::format("fx, fy, cx, cy: expected fx, fy > 0 and finite cx, cy, got {}, {}, {}, {}", fx,
                    fy, cx, cy));
  }
  return intrinsics;
}

MeshArrays MeshFromPly(const std::string& path) {
  // bop_toolkit's inout.load_ply: the file's vertices in file order, in the file's unit (mm).
  MeshLoadOptions options;
  options.join_identical_vertices = false;
  TriangleMesh mesh = [&] {
    py::gil_scoped_release release;
    return LoadMesh(path, options);
  }();
  if (mesh.faces.empty()) {
    throw InputError(path, "",
                     "expected a mesh with faces (a renderer draws triangles), got a point cloud "
                     "without faces");
  }
  return {std::move(mesh.vertices), std::move(mesh.faces)};
}

}  // namespace

void BindRenderer(py::module_& m) {
  py::class_<Renderer>(m, "Renderer",
                       "bop_toolkit's renderer interface (rendering/renderer.py) for depth: "
                       "add_object, then render_object(obj_id, R, t, fx, fy, cx, cy)['depth'] "
                       "and vsd_poses(..., renderer, obj_id). Images of width x height; the "
                       "buffers are kept between calls.")
      .def(py::init<int, int>(), py::arg("width"), py::arg("height"))
      .def_property_readonly("width", &Renderer::width)
      .def_property_readonly("height", &Renderer::height)
      .def(
          "add_object",
          [](Renderer& self, int obj_id, const py::object& model, const py::object& faces,
             bool skip_back_faces) {
            if (faces.is_none()) {
              if (py::isinstance<py::array>(model) || py::isinstance<py::list>(model)) {
                throw InputError(
                    "add_object: faces missing: expected add_object(obj_id, vertices, faces) or "
                    "add_object(obj_id, model_path)");
              }
              if (!py::isinstance<py::str>(model) && !py::hasattr(model, "__fspath__")) {
                throw InputError(
                    "model: expected a model path (str, os.PathLike) or vertices with faces");
              }
              const std::string path =
                  py::str(py::module_::import("os").attr("fspath")(model)).cast<std::string>();
              self.AddObject(obj_id, MeshFromPly(path), skip_back_faces);
            } else {
              self.AddObject(obj_id, MeshArg(model, faces), skip_back_faces);
            }
          },
          py::arg("obj_id"), py::arg("model"), py::arg("faces") = py::none(), py::kw_only(),
          py::arg("skip_back_faces") = true,
          "add_object(obj_id, model_path) reads a PLY model (bop_toolkit's call, its vertices "
          "in the file's unit: mm for BOP) or add_object(obj_id, vertices (N,3), faces (M,3) "
          "0-based). skip_back_faces: closed_surface_orientation is computed once here, and "
          "renders of a closed mesh skip the faces turned away, as evaluate does (render_depth's "
          "image with that closed_surface); False draws every face (render_depth's default). "
          "Replaces a model of that id.")
      .def("remove_object", &Renderer::RemoveObject, py::arg("obj_id"))
      .def("closed_surface", &Renderer::ClosedSurface, py::arg("obj_id"),
           "The closed_surface its renders pass to the rasteriser: closed_surface_orientation of "
           "the model, +1 or -1 (back faces skipped), or 0 (every face drawn).")
      .def(
          "render_object",
          [](Renderer& self, int obj_id, const py::object& r, const py::object& t, double fx,
             double fy, double cx, double cy) {
            const Rigid3 pose = PoseArg(r, t);
            const Intrinsics intrinsics = FocalArgs(fx, fy, cx, cy);
            FloatImage depth(
                {static_cast<py::ssize_t>(self.height()), static_cast<py::ssize_t>(self.width())});
            self.RenderObject(obj_id, pose, intrinsics, depth.mutable_data());
            py::dict out;
            out["depth"] = depth;
            return out;
          },
          py::arg("obj_id"), py::arg("R"), py::arg("t"), py::arg("fx"), py::arg("fy"),
          py::arg("cx"), py::arg("cy"),
          "{'depth': (H,W) float32}: the camera z of the model placed by R (3,3), t (3 numbers), "
          "in their unit (bop_toolkit: mm), 0 where no surface; render_depth(vertices, faces, R, "
          "t, K, width, height, closed_surface=closed_surface(obj_id))'s image (a new array each "
          "call).")
      .def_property_readonly("renders_drawn", &Renderer::renders_drawn,
                             "How many renders the calls so far drew.")
      .def_property_readonly("renders_reused", &Renderer::renders_reused,
                             "How many renders the calls so far reused (the pose that buffer "
                             "already showed).");

  m.def(
      "vsd_poses",
      [](const py::object& r_est, const py::object& t_est, const py::object& r_gt,
         const py::object& t_gt, const py::object& depth_test, const py::object& k, double delta,
         const std::vector<double>& taus, bool normalized_by_diameter, double diameter,
         const py::object& renderer_obj, int obj_id, const std::string& cost_type) {
        if (cost_type != "step") {
          throw InputError(
              fmt::format("cost_type: expected 'step' (BOP19's pixel cost), got '{}'", cost_type));
        }
        if (!py::isinstance<Renderer>(renderer_obj)) {
          throw InputError(fmt::format(
              "renderer: expected a posebench.Renderer, got {}",
              py::str(py::type::of(renderer_obj).attr("__name__")).cast<std::string>()));
        }
        Renderer& renderer = renderer_obj.cast<Renderer&>();
        const Rigid3 est = PoseArg(r_est, t_est, "R_est", "t_est");
        const Rigid3 gt = PoseArg(r_gt, t_gt, "R_gt", "t_gt");
        const FloatImage test = DepthArg(depth_test, "depth_test");
        if (test.shape(0) != renderer.height() || test.shape(1) != renderer.width()) {
          throw InputError(
              fmt::format("depth_test: expected the renderer's size {}x{} (H x W), got {}x{}",
                          renderer.height(), renderer.width(), test.shape(0), test.shape(1)));
        }
        if (!(delta >= 0.0)) throw InputError(fmt::format("delta: expected >= 0, got {}", delta));
        if (normalized_by_diameter && !(diameter > 0.0)) {
          throw InputError(fmt::format("diameter: expected > 0, got {}", diameter));
        }
        VsdParams params;
        params.delta = delta;
        params.taus = taus;
        params.diameter = diameter;
        params.normalized_by_diameter = normalized_by_diameter;
        return renderer.Vsd(obj_id, est, gt, View(test), IntrinsicsFrom(k), params);
      },
      py::arg("R_est"), py::arg("t_est"), py::arg("R_gt"), py::arg("t_gt"), py::arg("depth_test"),
      py::arg("K"), py::arg("delta"), py::arg("taus"), py::arg("normalized_by_diameter"),
      py::arg("diameter"), py::arg("renderer"), py::arg("obj_id"), py::arg("cost_type") = "step",
      "bop_toolkit's pose_error.vsd(R_est, t_est, R_gt, t_gt, depth_test, K, delta, taus, "
      "normalized_by_diameter, diameter, renderer, obj_id, cost_type='step') with renderer a "
      "posebench.Renderer: the model obj_id rendered at both poses (a pose the renderer's buffer "
      "already shows is not drawn again) and BOP19 VSD over the renders' bounds; the same errors, "
      "bit for bit, as vsd(render_object(est), render_object(gt), depth_test, K, ...). One "
      "error per tau.");
}

}  // namespace posebench::python
