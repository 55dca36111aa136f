// posebench.Dataset (frames, ground truth, models, a method's estimates), posebench.synth, and
// the predictors registry (posebench.predictors, posebench.predict): loaders/, synth/ and
// baselines/ over numpy arrays (docs/python.md).
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "baselines/registry.h"
#include "baselines/run.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/method_spec.h"
#include "eval/run_evaluation.h"
#include "loaders/open_dataset.h"
#include "python/bindings.h"
#include "python/models.h"
#include "synth/synth.h"

namespace py = pybind11;

namespace posebench::python {
namespace {

FrameId ParseFrame(const std::string& text) {
  const std::optional<FrameId> id = FrameId::Parse(text);
  if (!id) throw InputError(fmt::format("frame: expected 'SSSS/FFFFFF', got '{}'", text));
  return *id;
}

// Poses as arrays: R (n,3,3), t (n,3) metres, q_wxyz (n,4).
py::dict PoseArrays(const std::vector<Rigid3>& poses) {
  const auto n = static_cast<py::ssize_t>(poses.size());
  py::array_t<double> r({n, py::ssize_t{3}, py::ssize_t{3}});
  py::array_t<double> t({n, py::ssize_t{3}});
  py::array_t<double> q({n, py::ssize_t{4}});
  auto rv = r.mutable_unchecked<3>();
  auto tv = t.mutable_unchecked<2>();
  auto qv = q.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Rigid3& p = poses[i];
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) rv(i, a, b) = p.rotation(a, b);
      tv(i, a) = p.translation(a);
    }
    const std::array<double, 4> qw = QuaternionWxyzFromRotation(p.rotation);
    for (int a = 0; a < 4; ++a) qv(i, a) = qw[a];
  }
  py::dict out;
  out["R"] = r;
  out["t"] = t;
  out["q_wxyz"] = q;
  return out;
}

// Estimates as arrays; an invalid estimate has valid False and NaN pose arrays.
py::dict EstimateArrays(const std::vector<Estimate>& estimates, const ObjectClasses& classes) {
  std::vector<Rigid3> poses;
  std::vector<std::string> objects;
  std::vector<double> scores;
  std::vector<bool> valid;
  for (const Estimate& e : estimates) {
    poses.push_back(e.pose.pose);
    objects.push_back(classes.IsValidIndex(e.class_index) ? classes.Name(e.class_index)
                                                          : std::to_string(e.class_index));
    scores.push_back(e.score);
    valid.push_back(e.pose.ok());
  }
  py::dict out = PoseArrays(poses);
  out["objects"] = objects;
  out["scores"] = py::array_t<double>(static_cast<py::ssize_t>(scores.size()), scores.data());
  out["valid"] = py::array(py::cast(valid));
  return out;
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

py::list PredictorList() {
  py::list out;
  for (const PredictorInfo& p : Predictors()) {
    py::list options;
    for (const OptionSpec& o : p.options) {
      py::dict d;
      d["name"] = o.name;
      d["type"] = OptionTypeName(o.type);
      d["default"] = o.required ? py::object(py::none()) : py::object(py::str(o.default_value));
      d["required"] = o.required;
      d["meaning"] = o.meaning;
      d["choices"] = o.choices;
      options.append(d);
    }
    py::dict d;
    d["name"] = p.name;
    d["description"] = p.description;
    d["options"] = options;
    out.append(d);
  }
  return out;
}

py::list Predict(const std::string& root, const std::string& predictor,
                 const std::map<std::string, std::string>& settings, const std::string& frames,
                 const std::string& boxes, int window, int step, const std::string& layout,
                 const std::string& out) {
  RunSettings run{window, step};
  std::string error;
  if (!run.Check(&error)) throw InputError(error);
  PredictionRun result;
  std::unique_ptr<Dataset> dataset;
  {
    py::gil_scoped_release release;
    dataset = OpenDataset(root, layout);
    std::unique_ptr<Predictor> p = CreatePredictor(predictor, settings, *dataset, run);
    // The frames as `posebench predict --frames` takes them (docs/predictors.md).
    const std::vector<FrameId> listed = SelectFrames(*dataset, frames);
    const std::vector<SequenceFrames> schedule = ScheduleFrames(listed, run.step, frames);
    const std::unique_ptr<BoxSource> box_source = OpenBoxSource(boxes, *dataset);
    const PreparedRun prepared = PrepareRun(*dataset, schedule, *box_source, p->Needs(), nullptr);
    result = RunPredictor(*p, prepared, run, nullptr);
    if (!out.empty()) {
      WriteFileAtomically(out, [&](std::ostream& os) { WriteBopCsv(result, os); });
    }
  }
  py::list list;
  for (const FramePrediction& f : result.frames) {
    py::dict d = EstimateArrays(f.estimates, dataset->classes());
    d["frame"] = f.id.ToString();
    d["seconds"] = f.seconds;
    list.append(d);
  }
  return list;
}

}  // namespace

void BindData(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset", "A dataset: YCB-Video or BOP layout (as evaluate reads it).")
      .def(py::init<const std::string&, const std::string&, bool>(), py::arg("root"), py::kw_only(),
           py::arg("layout") = "auto", py::arg("nearest_rotation") = false)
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

  m.def(
      "synth",
      [](const std::string& out, uint64_t seed, int scenes, int frames, int keyframe_step,
         int threads) {
        synth::SynthOptions options;
        options.seed = seed;
        options.num_scenes = scenes;
        options.frames_per_scene = frames;
        options.keyframe_step = keyframe_step;
        options.threads = threads;
        synth::SynthSummary summary;
        {
          py::gil_scoped_release release;
          summary = synth::WriteSyntheticDataset(options, out);
        }
        py::dict methods;
        for (const synth::SynthMethod& method : summary.methods) {
          const std::string spec = method.SpecText(summary.root);
          methods[py::str(method.name)] = spec.substr(spec.find('=') + 1);
        }
        py::dict d;
        d["root"] = summary.root;
        d["scenes"] = summary.scenes;
        d["frames"] = summary.frames;
        d["keyframes"] = summary.keyframes;
        d["keyframe_instances"] = summary.keyframe_instances;
        d["methods"] = methods;
        return d;
      },
      py::arg("out"), py::kw_only(), py::arg("seed") = 1, py::arg("scenes") = 12,
      py::arg("frames") = 60, py::arg("keyframe_step") = 5, py::arg("threads") = 0,
      "posebench synth (docs/synthetic-dataset.md): writes the synthetic dataset to OUT; returns "
      "its counts and methods {NAME: 'FORMAT:PATH[:OPTION]'}, ready for posebench.evaluate.");
  m.def("predictors", &PredictorList,
        "The registered predictors (posebench predictors): name, description, options.");
  m.def("predict", &Predict, py::arg("dataset"), py::arg("predictor"),
        py::arg("settings") = std::map<std::string, std::string>{}, py::kw_only(),
        py::arg("frames") = "keyframes", py::arg("boxes") = "gt", py::arg("window") = 1,
        py::arg("step") = 1, py::arg("layout") = "auto", py::arg("out") = "",
        "posebench predict (docs/predictors.md): runs PREDICTOR with SETTINGS {key: value} "
        "causally over the frames (keyframes, all, or a list file); returns one dict per frame "
        "{frame, seconds, objects, scores, valid, R, t, q_wxyz}; out: also write the BOP19 CSV.");
}

}  // namespace posebench::python
