// posebench synth: write the built-in synthetic YCB-Video dataset and simulated methods
// (synth/synth.h; docs/synthetic-dataset.md).
#include <chrono>
#include <iostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "synth/synth.h"
#include "tools/command.h"
#include "tools/flags.h"

namespace posebench::cli {

Command SynthCommand() {
  return {
      "synth", CommandSummary("synth"), [](CLI::App& app) -> RunFunction {
        struct Args {
          std::string out;
          std::string images = "none";
          synth::SynthOptions options;
        };
        auto args = std::make_shared<Args>();
        app.add_option("--out", args->out,
                       "dataset root to write: created, or replaced when it holds a previous synth "
                       "output (synth.json)")
            ->required();
        app.add_option("--seed", args->options.seed, "random seed (same seed, same files)")
            ->capture_default_str();
        app.add_option("--scenes", args->options.num_scenes, "number of scenes, numbered from 0048")
            ->capture_default_str();
        app.add_option("--frames", args->options.frames_per_scene, "frames per scene")
            ->capture_default_str();
        app.add_option("--keyframe-step", args->options.keyframe_step,
                       "keyframes are frames 1, 1+step, 1+2*step, ...")
            ->capture_default_str();
        app.add_option("--images", args->images,
                       "which frames get depth/label/color PNGs: none|keyframes|all")
            ->capture_default_str();
        app.add_flag("--bop", args->options.bop,
                     "also write the keyframes in the BOP layout under bop/ (depth images, "
                     "scene_gt_info.json, models_info.json, test_targets_bop19.json)");
        app.add_option("--bop-dataset", args->options.bop_dataset,
                       "the BOP files in the layout of this BOP dataset instead (lm, lmo, tless, "
                       "tudl, icbin, itodd, hb, ycbv, ...; implies --bop): under NAME/, with its "
                       "test split folder, image size and obj_ids, and SimBOP's CSV "
                       "results_bop19/simbop_NAME-test.csv (docs/synthetic-dataset.md)");
        AddThreadsOption(app, args->options.threads,
                         "threads (0: all cores); the files do not depend on it");
        return [args] {
          const std::optional<synth::SynthImages> images = synth::ParseSynthImages(args->images);
          if (!images) {
            throw UsageError(
                fmt::format("--images {}: expected none, keyframes or all", args->images));
          }
          args->options.images = *images;
          CheckOptions(args->options, FlagNames()
                                          .Add("num_scenes", "--scenes")
                                          .Add("frames_per_scene", "--frames")
                                          .Add("keyframe_step", "--keyframe-step")
                                          .Add("threads", "--threads")
                                          .Add("bop_dataset", "--bop-dataset"));
          const auto start = std::chrono::steady_clock::now();
          // Written into a staging folder beside --out that replaces it in one step: --out
          // holds the complete old or the complete new dataset, whenever the run stops.
          synth::SynthSummary s;
          WriteDirectoryAtomically(args->out, "synth.json", [&](const std::string& staging) {
            s = synth::WriteSyntheticDataset(args->options, staging, &std::cerr);
          });
          s.root = args->out;
          const double seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::cout << fmt::format(
              "wrote {}: {} scenes, {} frames ({} keyframes, {} with images), {} keyframe "
              "instances, mean visible fraction {:.3f}, in {:.1f} s\n",
              s.root, s.scenes, s.frames, s.keyframes, s.images, s.keyframe_instances,
              s.mean_keyframe_visible_fraction, seconds);
          std::cout << "simulated methods (posebench evaluate --dataset " << s.root
                    << " --method SPEC):\n";
          for (const synth::SynthMethod& m : s.methods) {
            std::cout << fmt::format("  {}\n      {}\n", m.SpecText(s.root), m.summary);
          }
          return 0;
        };
      }};
}

}  // namespace posebench::cli
