// The built-in synthetic YCB-Video dataset (`posebench synth`, and the data of `posebench demo`):
// scenes, models, ground truth and optionally images in the YCB-Video layout, plus the files of
// five simulated methods in the real result formats. docs/synthetic-dataset.md describes every
// file, option and error model.
//
// Deterministic: the same options (whatever `threads`) give byte-identical files.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace posebench::synth {

enum class SynthImages { kNone, kKeyframes, kAll };
const char* SynthImagesName(SynthImages images);  // "none" | "keyframes" | "all"
std::optional<SynthImages> ParseSynthImages(std::string_view text);

struct SynthOptions {
  uint64_t seed = 1;
  int first_scene = 48;  // scenes first_scene .. first_scene + num_scenes - 1
  int num_scenes = 12;
  int frames_per_scene = 60;  // frames 000001 .. of every scene, each with a -meta.mat
  int keyframe_step = 5;      // keyframes are frames 1, 1 + step, 1 + 2 step, ...
  int min_objects = 3;        // objects per scene, uniform in [min_objects, max_objects]
  int max_objects = 9;
  int video_window = 10;    // T of the video method: min(video_window, keyframe's frame number)
  int model_points = 2620;  // points per models/<obj>/points.xyz
  SynthImages images = SynthImages::kNone;  // which frames get depth / label / color PNGs
  int threads = 0;                          // 0: OpenMP's default; the files do not depend on it
  // Also the keyframes in the BOP layout under bop/ (synth/bop_files.h): depth images,
  // scene_gt(_info).json, models_info.json, test_targets_bop19.json.
  bool bop = false;
  // `synth --bop-dataset NAME` (implies bop): the BOP files in the layout of that BOP dataset
  // (lm, lmo, tless, itodd, ...: synth/bop_files.h BopLayout::For) under NAME/ instead of bop/,
  // and SimBOP's CSV in its obj_ids as results_bop19/simbop_NAME-test.csv. Empty: bop/.
  std::string bop_dataset;

  // False with a message naming the field, its value and the rule when an option is invalid.
  bool Check(std::string* error) const;
};

// A simulated method's files, enough to build an evaluate --method spec (eval/method_spec.h).
struct SynthMethod {
  std::string name;     // "SimPoseCNN", ...
  std::string format;   // posecnn | densefusion | bop | videopose
  std::string path;     // folder or file, relative to the dataset root
  std::string option;   // posecnn: the variable; densefusion: "rois=<PoseCNN folder>"; else empty
  std::string summary;  // its character, one line

  // "NAME=FORMAT:ROOT/PATH[:OPTION]" (a densefusion rois= folder also under ROOT).
  std::string SpecText(const std::string& root) const;
};

// The methods WriteSyntheticDataset writes, in table order (the video method last).
std::vector<SynthMethod> SynthMethods();

struct SynthSummary {
  std::string root;
  int scenes = 0;
  int frames = 0;     // frames with a -meta.mat
  int keyframes = 0;  // lines of image_sets/keyframe.txt
  int images = 0;     // frames with PNGs
  int keyframe_instances = 0;
  double mean_keyframe_visible_fraction = 0.0;
  std::vector<SynthMethod> methods;
};

// Writes the dataset with its root at `out_dir` (created when missing; files already there are
// overwritten, others left alone): image_sets/, models/, data/, results_*/, synth.json.
// Progress lines go to `progress` when not null. Throws InputError when a file cannot be
// written, UsageError when `options` fail Check().
SynthSummary WriteSyntheticDataset(const SynthOptions& options, const std::string& out_dir,
                                   std::ostream* progress = nullptr);

}  // namespace posebench::synth
