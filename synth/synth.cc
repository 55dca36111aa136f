#include "synth/synth.h"

#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_output.h"
#include "core/object_classes.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/text.h"
#include "core/version.h"
#include "loaders/bop/bop_dataset_params.h"
#include "loaders/models/mesh.h"
#include "synth/bop_files.h"
#include "synth/formats.h"
#include "synth/methods.h"
#include "synth/random.h"
#include "synth/scene.h"
#include "synth/shapes.h"

namespace posebench::synth {
namespace {

// Stream tags for DeriveSeed: one independent random stream per (purpose, scene, frame).
enum Tag : uint64_t { kTagPoseCnn = 1, kTagDenseFusion, kTagBop, kTagVideo, kTagModelPoints };

constexpr const char* kPoseCnnDir = "results_PoseCNN_RSS2018";
constexpr const char* kDenseFusionDir = "results_DenseFusion";
constexpr const char* kVideoPoseDir = "results_VideoPose";
constexpr const char* kBopCsv = "results_bop19/simbop_ycbv-test.csv";

bool CheckRange(const char* field, long long value, long long lo, long long hi,
                std::string* error) {
  if (value >= lo && value <= hi) return true;
  if (error)
    *error =
        fmt::format("SynthOptions::{} = {}: expected a value in [{}, {}]", field, value, lo, hi);
  return false;
}

std::string Join(const std::string& root, const std::string& path) {
  return (std::filesystem::path(root) / path).string();
}

void WriteModels(const std::vector<TriangleMesh>& shapes, int points, const std::string& root,
                 int threads) {
  ParallelFor(21, threads, [&](int64_t i) {
    const int c = static_cast<int>(i) + 1;
    const std::string dir = Join(root, fmt::format("models/{}", kYcbvClassNames[c - 1]));
    const std::vector<Eigen::Vector3d> samples = SampleSurface(
        shapes[c - 1], points, DeriveSeed(0, {kTagModelPoints, static_cast<uint64_t>(c)}));
    WriteFileAtomically(dir + "/points.xyz", [&](std::ostream& out) {
      std::string text;
      for (const Eigen::Vector3d& p : samples)
        text += fmt::format("{:.6f} {:.6f} {:.6f}\n", p.x(), p.y(), p.z());
      out << text;
    });
    ObjWriteOptions obj;
    obj.mtl_file = "textured.mtl";
    obj.comment = fmt::format("posebench synthetic stand-in for {}", kYcbvClassNames[c - 1]);
    WriteObj(shapes[c - 1], dir + "/textured.obj", obj);
    const Eigen::Vector3d rgb = ShapeColor(c);
    WriteFileAtomically(dir + "/textured.mtl", [&](std::ostream& out) {
      out << fmt::format("newmtl material_0\nKa 0 0 0\nKd {:.3f} {:.3f} {:.3f}\nKs 0 0 0\n",
                         rgb.x(), rgb.y(), rgb.z());
    });
  });
}

nlohmann::ordered_json DescriptionJson(const SynthOptions& o, const SynthSummary& s) {
  nlohmann::ordered_json j;
  j["generator"] = fmt::format("posebench {} synth", kVersion);
  j["options"] = {{"seed", o.seed},
                  {"first_scene", o.first_scene},
                  {"num_scenes", o.num_scenes},
                  {"frames_per_scene", o.frames_per_scene},
                  {"keyframe_step", o.keyframe_step},
                  {"min_objects", o.min_objects},
                  {"max_objects", o.max_objects},
                  {"video_window", o.video_window},
                  {"model_points", o.model_points},
                  {"images", SynthImagesName(o.images)}};
  if (o.bop) j["options"]["bop"] = true;  // absent when false: older files stay the same
  if (!o.bop_dataset.empty()) j["options"]["bop_dataset"] = o.bop_dataset;
  j["counts"] = {
      {"scenes", s.scenes},
      {"frames", s.frames},
      {"keyframes", s.keyframes},
      {"frames_with_images", s.images},
      {"keyframe_instances", s.keyframe_instances},
      {"mean_keyframe_visible_fraction", std::round(s.mean_keyframe_visible_fraction * 1e6) / 1e6}};
  j["methods"] = nlohmann::ordered_json::array();
  for (const SynthMethod& m : s.methods) {
    j["methods"].push_back({{"name", m.name},
                            {"format", m.format},
                            {"path", m.path},
                            {"option", m.option},
                            {"spec", m.SpecText(".")},
                            {"summary", m.summary}});
  }
  return j;
}

}  // namespace

const char* SynthImagesName(SynthImages images) {
  switch (images) {
    case SynthImages::kNone:
      return "none";
    case SynthImages::kKeyframes:
      return "keyframes";
    case SynthImages::kAll:
      return "all";
  }
  return "none";
}

std::optional<SynthImages> ParseSynthImages(std::string_view text) {
  for (SynthImages i : {SynthImages::kNone, SynthImages::kKeyframes, SynthImages::kAll}) {
    if (text == SynthImagesName(i)) return i;
  }
  return std::nullopt;
}

bool SynthOptions::Check(std::string* error) const {
  if (!CheckRange("first_scene", first_scene, 0, 9999, error)) return false;
  if (!CheckRange("num_scenes", num_scenes, 1, 10000 - first_scene, error)) return false;
  if (!CheckRange("frames_per_scene", frames_per_scene, 1, 999999, error)) return false;
  if (!CheckRange("keyframe_step", keyframe_step, 1, 999999, error)) return false;
  if (!CheckRange("min_objects", min_objects, 1, 9, error)) return false;
  if (!CheckRange("max_objects", max_objects, min_objects, 9, error)) return false;
  if (!CheckRange("video_window", video_window, 1, 1000, error)) return false;
  if (!CheckRange("model_points", model_points, 1, 1000000, error)) return false;
  if (!CheckRange("threads", threads, 0, kMaxThreads, error)) return false;
  if (!bop_dataset.empty()) {
    const std::optional<BopDatasetParams> params = FindBopDatasetParams(bop_dataset);
    if (!params) {
      if (error) {
        *error = "SynthOptions::bop_dataset = '" + bop_dataset +
                 "': " + UnknownChoiceMessage("BOP dataset", bop_dataset, KnownBopDatasets());
      }
      return false;
    }
    // Its scenes are the dataset's test scenes (BopLayout::scene_ids).
    const int most = static_cast<int>(params->scene_ids.size());
    if (bop_dataset != "ycbv" && num_scenes > most) {
      if (error) {
        *error = fmt::format(
            "SynthOptions::num_scenes = {}: expected at most {} with bop_dataset {} (the test "
            "scenes of bop_toolkit's dataset_params.py)",
            num_scenes, most, bop_dataset);
      }
      return false;
    }
  }
  return true;
}

std::string SynthMethod::SpecText(const std::string& root) const {
  std::string text = fmt::format("{}={}:{}", name, format, Join(root, path));
  if (format == "densefusion" && option.starts_with("rois=")) {
    text += ":rois=" + Join(root, option.substr(5));
  } else if (!option.empty()) {
    text += ":" + option;
  }
  return text;
}

std::vector<SynthMethod> SynthMethods() {
  return {
      {"SimPoseCNN", "posecnn", kPoseCnnDir, "poses",
       "PoseCNN-like: coarse poses (unnormalised quaternions), errors and misses grow with "
       "occlusion"},
      {"SimPoseCNN+ICP", "posecnn", kPoseCnnDir, "poses_icp",
       "the same detections refined: accurate when the start was close, stuck when it was far"},
      {"SimDenseFusion", "densefusion", kDenseFusionDir, std::string("rois=") + kPoseCnnDir,
       "one pose per PoseCNN roi, more accurate and more robust to occlusion"},
      {"SimBOP", "bop", kBopCsv, "",
       "BOP19 CSV: its own detections, accurate rotations, larger depth error"},
      {"SimVideoPose", "videopose", kVideoPoseDir, "",
       "tracks the PoseCNN detections over T frames: noise averages out with temporal context"},
  };
}

SynthSummary WriteSyntheticDataset(const SynthOptions& options, const std::string& out_dir,
                                   std::ostream* progress) {
  std::string error;
  if (!options.Check(&error)) throw UsageError(error);
  std::vector<TriangleMesh> shapes;
  for (int c = 1; c <= 21; ++c) shapes.push_back(MakeYcbvShape(c));

  SceneLayoutOptions layout;
  layout.min_objects = options.min_objects;
  layout.max_objects = options.max_objects;
  layout.frames = options.frames_per_scene;
  const std::vector<std::vector<int>> scene_classes =
      DealSceneClasses(layout, options.seed, options.num_scenes);
  std::vector<Scene> scenes(options.num_scenes);
  ParallelFor(options.num_scenes, options.threads, [&](int64_t s) {
    scenes[s] = MakeScene(layout, options.seed, options.first_scene + static_cast<int>(s),
                          scene_classes[s], shapes);
  });

  struct Keyframe {
    int scene;  // position in `scenes`
    int frame;  // 0-based frame index
  };
  std::vector<Keyframe> keyframes;
  for (int s = 0; s < options.num_scenes; ++s) {
    for (int f = 0; f < options.frames_per_scene; f += options.keyframe_step)
      keyframes.push_back({s, f});
  }
  const auto is_keyframe = [&](int f) { return f % options.keyframe_step == 0; };
  const auto wants_images = [&](int f) {
    return options.images == SynthImages::kAll ||
           (options.images == SynthImages::kKeyframes && is_keyframe(f));
  };

  // Ground truth of every frame: render, measure, write meta / box (and images).
  const int frames = options.frames_per_scene;
  const int64_t total_frames = static_cast<int64_t>(options.num_scenes) * frames;
  std::vector<std::vector<FrameView>> views(options.num_scenes, std::vector<FrameView>(frames));
  {
    Progress bar("synth: frames", total_frames, progress);
    InitPngEncoder();  // before the worker threads (synth/formats.h)
    ParallelFor(total_frames, options.threads, [&](int64_t item) {
      const int s = static_cast<int>(item / frames), f = static_cast<int>(item % frames);
      thread_local std::unique_ptr<Rasterizer> rasterizer;
      const Intrinsics intrinsics = SceneCamera(scenes[s].scene_id);
      if (!rasterizer)
        rasterizer = std::make_unique<Rasterizer>(intrinsics, kImageWidth, kImageHeight);
      const bool images = wants_images(f);
      FrameView view = RenderFrame(scenes[s], f, shapes, intrinsics, images, *rasterizer);
      const std::string prefix =
          Join(out_dir, fmt::format("data/{:04d}/{:06d}", view.id.scene, view.id.frame));
      WriteMeta(view, intrinsics, prefix + "-meta.mat");
      WriteBoxes(view, prefix + "-box.txt");
      if (images) WriteImages(view, *rasterizer, prefix);
      views[s][f] = std::move(view);
      bar.Add();
    });
    bar.Finish();
  }

  // The simulated methods, keyframe by keyframe (file names are 0-based keyframe positions).
  const bool write_bop = options.bop || !options.bop_dataset.empty();
  BopLayout bop_layout = BopLayout::For(options.bop_dataset);
  bop_layout.first_scene = options.first_scene;
  const bool dataset_csv = !options.bop_dataset.empty() && options.bop_dataset != "ycbv";
  std::vector<std::string> bop_rows(keyframes.size());
  std::vector<std::string> dataset_rows(keyframes.size());  // in the dataset's obj_ids
  std::vector<BopFrame> bop_frames(write_bop ? keyframes.size() : 0);
  {
    Progress bar("synth: methods", static_cast<int64_t>(keyframes.size()), progress);
    ParallelFor(static_cast<int64_t>(keyframes.size()), options.threads, [&](int64_t k) {
      const Keyframe& key = keyframes[k];
      const FrameView& view = views[key.scene][key.frame];
      const auto seed = [&](Tag tag) {
        return DeriveSeed(options.seed, {tag, static_cast<uint64_t>(view.id.scene),
                                         static_cast<uint64_t>(view.id.frame)});
      };
      const PoseCnnFrame posecnn = SimulatePoseCnn(view, seed(kTagPoseCnn));
      WritePoseCnn(posecnn, Join(out_dir, fmt::format("{}/{:06d}.mat", kPoseCnnDir, k)));
      WriteDenseFusion(SimulateDenseFusion(view, posecnn, seed(kTagDenseFusion)),
                       Join(out_dir, fmt::format("{}/{:04d}.mat", kDenseFusionDir, k)));
      double time_s = 0.0;
      const std::vector<SimEstimate> bop = SimulateBopMethod(view, seed(kTagBop), &time_s);
      bop_rows[k] = BopCsvRows(view.id, bop, time_s);
      if (dataset_csv) {
        std::vector<SimEstimate> mapped;
        for (SimEstimate e : bop) {
          e.class_index = bop_layout.ObjId(e.class_index);
          if (e.class_index != 0) mapped.push_back(e);
        }
        dataset_rows[k] =
            BopCsvRows(FrameId{bop_layout.SceneId(view.id.scene), view.id.frame}, mapped, time_s);
      }
      const int window_size = std::min(options.video_window, key.frame + 1);
      std::vector<FrameView> window;
      std::vector<FrameId> window_ids;
      for (int f = key.frame - window_size + 1; f <= key.frame; ++f) {
        window.push_back(views[key.scene][f]);
        window_ids.push_back(views[key.scene][f].id);
      }
      WriteVideoPose(window_ids, posecnn, SimulateVideoMethod(window, posecnn, seed(kTagVideo)),
                     Join(out_dir, fmt::format("{}/{:04d}.mat", kVideoPoseDir, k)));
      if (write_bop) bop_frames[k] = WriteBopFrame(view, shapes, out_dir, bop_layout);
      bar.Add();
    });
    bar.Finish();
  }
  WriteFileAtomically(Join(out_dir, kBopCsv), [&](std::ostream& out) {
    out << kBopCsvHeader;
    for (const std::string& rows : bop_rows) out << rows;
  });

  WriteModels(shapes, options.model_points, out_dir, options.threads);
  if (dataset_csv) {
    WriteFileAtomically(
        Join(out_dir, fmt::format("results_bop19/simbop_{}-test.csv", options.bop_dataset)),
        [&](std::ostream& out) {
          out << kBopCsvHeader;
          for (const std::string& rows : dataset_rows) out << rows;
        });
  }
  if (write_bop) WriteBopFiles(bop_frames, shapes, out_dir, bop_layout);
  WriteFileAtomically(Join(out_dir, "image_sets/classes.txt"), [&](std::ostream& out) {
    for (std::string_view name : kYcbvClassNames) out << name << "\n";
  });
  WriteFileAtomically(Join(out_dir, "image_sets/keyframe.txt"), [&](std::ostream& out) {
    for (const Keyframe& key : keyframes) out << views[key.scene][key.frame].id.ToString() << "\n";
  });

  SynthSummary summary;
  summary.root = out_dir;
  summary.scenes = options.num_scenes;
  summary.frames = static_cast<int>(total_frames);
  summary.keyframes = static_cast<int>(keyframes.size());
  for (int f = 0; f < frames; ++f) summary.images += wants_images(f) ? options.num_scenes : 0;
  double visible_sum = 0.0;
  for (const Keyframe& key : keyframes) {
    for (const InstanceView& inst : views[key.scene][key.frame].instances) {
      ++summary.keyframe_instances;
      visible_sum += inst.visible_fraction;
    }
  }
  summary.mean_keyframe_visible_fraction =
      summary.keyframe_instances > 0 ? visible_sum / summary.keyframe_instances : 0.0;
  summary.methods = SynthMethods();
  WriteFileAtomically(Join(out_dir, "synth.json"), [&](std::ostream& out) {
    out << DumpJson(DescriptionJson(options, summary), 2) << "\n";
  });
  return summary;
}

}  // namespace posebench::synth
