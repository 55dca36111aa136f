#include "tools/predict_run.h"

#include <fmt/format.h>

namespace posebench::cli {

void AddPredictorRunOptions(CLI::App& app, PredictorRunArgs& args) {
  app.add_option("--dataset", args.dataset, "dataset root (YCB-Video or BOP layout)")->required();
  app.add_option("--layout", args.layout, "ycbv, bop or auto (default)")
      ->check(CLI::IsMember({"auto", "ycbv", "bop"}));
  app.add_option("--predictor", args.predictor, "predictor name (see posebench predictors)")
      ->required();
  app.add_option("--set", args.settings,
                 "predictor option KEY=VALUE (repeatable; base.KEY=VALUE for a wrapped one)");
  app.add_option("--boxes", args.boxes,
                 "objects to estimate: gt (default, ground-truth boxes) or posecnn:DIR (the "
                 "rois of a PoseCNN dump)");
  app.add_option("--frames", args.frames,
                 "keyframes (default: the dataset's image_sets/keyframe.txt), all (every frame "
                 "of those sequences) or a list file of SSSS/FFFFFF lines in time order");
  app.add_option("--step", args.step, "show every S-th frame of each sequence (default 1)");
  app.add_flag("--quiet", args.quiet, "no progress on stderr");
}

std::vector<FrameId> SelectPredictFrames(const Dataset& dataset, const std::string& frames) {
  if (frames.empty() || frames == "keyframes") return dataset.DefaultFrames();
  if (frames == "all") return AllFrames(dataset);
  return ReadFrameList(frames);
}

std::string FramesLabel(const std::string& frames) { return frames.empty() ? "keyframes" : frames; }

std::string RateLine(const PredictionRun& run) {
  return fmt::format("{} frames in {:.3f} s: {:.1f} frames/s, {:.1f} object-windows/s",
                     run.frames.size(), run.seconds, run.FramesPerSecond(), run.ObjectsPerSecond());
}

}  // namespace posebench::cli
