#include "baselines/baselines_testing.h"

#include "baselines/registry.h"
#include "eval/method_spec.h"
#include "synth/synth.h"
#include "tests/cli_runner.h"

namespace posebench::testing_support {

std::string WriteTestDataset(const std::string& name, int num_scenes, int frames_per_scene) {
  const std::string root = FreshDir(name);
  synth::SynthOptions options;
  options.num_scenes = num_scenes;
  options.frames_per_scene = frames_per_scene;
  options.keyframe_step = 1;
  options.video_window = 3;
  options.threads = 1;
  synth::WriteSyntheticDataset(options, root);
  return root;
}

std::map<std::string, std::string> DumpSettings(const std::string& format,
                                                const std::string& root) {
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

}  // namespace posebench::testing_support
