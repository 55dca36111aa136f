#include "tests/support/baselines_testing.h"

#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "baselines/registry.h"
#include "core/object_classes.h"
#include "eval/method_spec.h"
#include "loaders/mat/mat_writer.h"
#include "loaders/open_dataset.h"
#include "synth/heads/synthetic_features.h"
#include "synth/heads/synthetic_weights.h"
#include "synth/synth.h"
#include "tests/support/cli_runner_testing.h"

namespace posebench::testing_support {

namespace {

// PoseRBPF's two output forms (docs/formats-poserbpf.md) of the ground truth moved by 1 cm:
// ROOT/poserbpf_mat/SSSS_FFFFFF.mat and ROOT/poserbpf_logs/Pose_<obj>_seq1.txt.
void WritePoseRbpfFiles(const std::string& root) {
  const auto dataset = OpenYcbvDataset(root);
  std::filesystem::create_directories(root + "/poserbpf_logs");
  std::map<int, std::ofstream> logs;
  for (const FrameId& id : dataset->DefaultFrames()) {
    const FrameGt gt = dataset->LoadFrameGt(id);
    const size_t n = gt.instances.size();
    std::vector<double> rois(n * 7, 0.0);
    std::vector<double> poses(n * 7, 0.0);
    for (size_t k = 0; k < n; ++k) {
      const GtInstance& inst = gt.instances[k];
      const std::array<double, 4> q = QuaternionWxyzFromRotation(inst.cam_from_model.rotation);
      const Eigen::Vector3d t = inst.cam_from_model.translation + Eigen::Vector3d(0.01, 0, 0);
      const double row[7] = {0, static_cast<double>(inst.class_index - 1), 10, 10, 50, 50, 0.9};
      const double pose[7] = {q[0], q[1], q[2], q[3], t.x(), t.y(), t.z()};
      for (size_t c = 0; c < 7; ++c) {
        rois[k + n * c] = row[c];  // column-major
        poses[k + n * c] = pose[c];
      }
      const std::string name = ObjectClasses::Ycbv().Name(inst.class_index);
      std::ofstream& log = logs[inst.class_index];
      if (!log.is_open()) log.open(root + "/poserbpf_logs/Pose_" + name + "_seq1.txt");
      log << fmt::format("{} {} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} {:.5f} \n", name,
                         id.ToString(), t.x(), t.y(), t.z(), q[0], q[1], q[2], q[3]);
    }
    MatWriter out = MatWriter::Create(
        fmt::format("{}/poserbpf_mat/{:04d}_{:06d}.mat", root, id.scene, id.frame));
    out.WriteDouble("rois", rois, {n, 7});
    out.WriteDouble("poses", poses, {n, 7});
    out.Close();
  }
}

}  // namespace

std::string WriteTestDataset(const std::string& name, int num_scenes, int frames_per_scene) {
  const std::string root = FreshDir(name);
  synth::SynthOptions options;
  options.num_scenes = num_scenes;
  options.frames_per_scene = frames_per_scene;
  options.keyframe_step = 1;
  options.video_window = 3;
  options.threads = 1;
  synth::WriteSyntheticDataset(options, root);
  WritePoseRbpfFiles(root);
  return root;
}

std::map<std::string, std::string> DumpSettings(const std::string& format,
                                                const std::string& root) {
  if (format == "poserbpf") return {{"path", root + "/poserbpf_mat"}};
  if (format == "poserbpf-log") return {{"path", root + "/poserbpf_logs"}};
  for (const synth::SynthMethod& m : synth::SynthMethods()) {
    if (m.format != format) continue;
    const MethodSpec spec = ParseMethodSpec(m.SpecText(root));
    std::map<std::string, std::string> settings = {{"path", spec.path}};
    if (format == "posecnn") settings["variable"] = spec.option.empty() ? "poses" : spec.option;
    if (format == "densefusion" && !spec.option.empty()) settings["rois"] = spec.option;
    return settings;
  }
  return {};
}

PredictionRun RunOn(const Dataset& dataset, const std::string& predictor,
                    const std::map<std::string, std::string>& settings,
                    const std::vector<FrameId>& frames, int window) {
  const RunSettings run{window, 1};
  const std::unique_ptr<Predictor> p = CreatePredictor(predictor, settings, dataset, run);
  const std::unique_ptr<BoxSource> boxes = OpenBoxSource("gt", dataset);
  const PreparedRun prepared =
      PrepareRun(dataset, ScheduleFrames(frames, 1, "test"), *boxes, p->Needs(), nullptr);
  return RunPredictor(*p, prepared, run, nullptr);
}

std::map<std::string, std::string> NetPredictorTestSettings(const std::string& predictor,
                                                            const std::string& root) {
  if (predictor != "videopose_transformer" && predictor != "convgru") return {};
  const std::string dir = root + "/net_predictors/" + predictor;
  const std::string weights = dir + "/weights.safetensors";
  if (!std::filesystem::exists(weights)) {
    const auto dataset = OpenYcbvDataset(root);
    std::set<int> scene_set;
    for (const FrameId& id : dataset->DefaultFrames()) scene_set.insert(id.scene);
    const std::vector<int> scenes(scene_set.begin(), scene_set.end());
    SyntheticFeatureOptions features;
    if (predictor == "videopose_transformer") {
      features.feature_shape = {32};
      WriteSyntheticFeatureDumps(*dataset, scenes, dir + "/features", features);
      synth::PoseEncodingTransformerWeights(32, 2, 4, 16).Write(weights);
    } else {
      synth::ConvGruSizes sizes;
      sizes.c_in = 4;
      sizes.roi = 3;
      sizes.hidden = {5, 3};
      sizes.regressor_hidden = 8;
      features.encode_pose = false;
      features.feature_shape = {4, 3, 3};
      WriteSyntheticFeatureDumps(*dataset, scenes, dir + "/features", features);
      synth::RandomConvGruWeights(sizes, 7).Write(weights);
    }
  }
  return {{"weights", weights}, {"features", dir + "/features"}};
}

}  // namespace posebench::testing_support
