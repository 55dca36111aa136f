// posebench.Dataset (frames, ground truth, models, a method's estimates): loaders/ over numpy
// arrays (docs/python.md). posebench.synth, predictors and predict are vision_bindings.cc.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/method_spec.h"
#include "eval/run_evaluation.h"
#include "loaders/open_dataset.h"
#include "python/bindings.h"
#include "python/estimate_arrays.h"
#include "python/inputs.h"
#include "python/models.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

FrameId ParseFrame(const std::string& text) {
  const std::optional<FrameId> id = FrameId::Parse(text);
  if (!id) throw InputError(fmt::format("frame: expected 'SSSS/FFFFFF', got '{}'", text));
  return *id;
}

class PyDataset {
 public:
  PyDataset(const std::string& root, const std::string& layout, bool nearest_rotation) {
    py::gil_scoped_release release;
    rotations_ = nearest_rotation ? RotationMode::kNearestRotation : RotationMode::kAsStored;
    dataset_ = OpenDataset(root, layout, rotations_);
  }
  const Dataset& dataset() const { return *dataset_; }

  std::vector<std::string> Frames() const {
    std::vector<std::string> out;
    for (const FrameId& id : dataset_->DefaultFrames()) out.push_back(id.ToString());
    return out;
  }
  py::dict GroundTruth(const std::string& frame) const {
    FrameGt gt;
    {
      py::gil_scoped_release release;
      gt = dataset_->LoadFrameGt(ParseFrame(frame));
    }
    std::vector<Rigid3> poses;
    std::vector<std::string> objects;
    for (const GtInstance& g : gt.instances) {
      poses.push_back(g.cam_from_model);
      objects.push_back(dataset_->classes().Name(g.class_index));
    }
    py::dict out = PoseArrays(poses);
    out["frame"] = gt.id.ToString();
    out["objects"] = objects;
    py::array_t<double> k({py::ssize_t{3}, py::ssize_t{3}});
    const Eigen::Matrix3d km = gt.intrinsics.Matrix();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) k.mutable_at(a, b) = km(a, b);
    }
    out["K"] = k;
    return out;
  }
  std::shared_ptr<Models> LoadModels() const {
    std::map<std::string, std::vector<Eigen::Vector3d>> sets;
    {
      py::gil_scoped_release release;
      for (int c = 1; c <= dataset_->classes().size(); ++c) {
        sets[dataset_->classes().Name(c)] = dataset_->LoadModelPoints(c);
      }
    }
    return Models::FromSets(std::move(sets));
  }
  py::dict Estimates(const std::string& spec, const std::string& frame) const {
    FrameEstimates estimates;
    {
      py::gil_scoped_release release;
      const MethodInput method = OpenMethod(ParseMethodSpec(spec), *dataset_, rotations_);
      const FrameId id = ParseFrame(frame);
      std::optional<FrameEstimates> read = method.dump->ReadIfPresent(id);
      if (!read) {
        throw InputError(
            method.dump->PathFor(id), "",
            "a result for frame " + id.ToString() + " " + method.dump->MissingReason(id));
      }
      estimates = std::move(*read);
    }
    return EstimateArrays(estimates.estimates, dataset_->classes());
  }

 private:
  RotationMode rotations_ = RotationMode::kAsStored;
  std::unique_ptr<Dataset> dataset_;
};

}  // namespace

void BindData(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset", "A dataset: YCB-Video or BOP layout (as evaluate reads it).")
      .def(py::init([](const py::object& root, const std::string& layout, bool nearest_rotation) {
             return std::make_unique<PyDataset>(StringArg(root, "root"), layout, nearest_rotation);
           }),
           py::arg("root"), py::kw_only(), py::arg("layout") = "auto",
           py::arg("nearest_rotation") = false)
      .def("__repr__",
           [](const PyDataset& d) {
             return fmt::format("<posebench.Dataset '{}' ({} layout, {} classes)>",
                                d.dataset().root(), d.dataset().layout(),
                                d.dataset().classes().size());
           })
      .def_property_readonly("root", [](const PyDataset& d) { return d.dataset().root(); })
      .def_property_readonly("layout", [](const PyDataset& d) { return d.dataset().layout(); })
      .def_property_readonly("classes",
                             [](const PyDataset& d) { return d.dataset().classes().names(); })
      .def("frames", &PyDataset::Frames,
           "The default frames ('SSSS/FFFFFF'): YCB-Video keyframes, every BOP frame.")
      .def("ground_truth", &PyDataset::GroundTruth, py::arg("frame"),
           "{frame, K (3,3), objects [n names], R (n,3,3), t (n,3) metres, q_wxyz (n,4)}.")
      .def("models", &PyDataset::LoadModels, "posebench.Models of every class of the dataset.")
      .def("estimates", &PyDataset::Estimates, py::arg("method"), py::arg("frame"),
           "One frame of a method's results as evaluate reads them; method: "
           "'NAME=FORMAT:PATH[:OPTION]'. {objects, scores (n,), valid (n,), R, t, q_wxyz}.");
}

}  // namespace posebench::python
