#include "synth/heads/synthetic_features.h"

#include <filesystem>
#include <random>
#include <set>

#include "core/error.h"
#include "loaders/open_dataset.h"
#include "nets/feature_dump.h"
#include "synth/heads/synthetic_weights.h"

namespace posebench {

std::vector<std::string> WriteSyntheticFeatureDumps(const Dataset& dataset,
                                                    const std::vector<int>& scenes,
                                                    const std::string& folder,
                                                    const SyntheticFeatureOptions& options) {
  POSEBENCH_CHECK(!options.encode_pose || options.feature_shape.size() == 1);
  std::vector<std::string> paths;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  int64_t size = 1;
  for (int64_t s : options.feature_shape) size *= s;
  for (int scene : scenes) {
    std::vector<FrameGt> frames;
    for (int f = 1; dataset.HasFrame({scene, f}); ++f) {
      if (options.max_frames_per_scene > 0 && f > options.max_frames_per_scene) break;
      frames.push_back(dataset.LoadFrameGt({scene, f}));
    }
    if (frames.empty()) {
      throw InputError(dataset.AnnotationPath({scene, 1}), "",
                       "a frame 1 of scene " + std::to_string(scene));
    }
    nets::FeatureDump dump;
    dump.feature_shape = options.feature_shape;
    for (const FrameGt& gt : frames) {
      dump.slots = std::max<int64_t>(dump.slots, static_cast<int64_t>(gt.instances.size()));
    }
    dump.metadata = {{"backbone", options.encode_pose ? "synthetic pose encoding" : "random"},
                     {"box_source", "ground truth (projected centre)"},
                     {"dataset", dataset.root()}};
    for (const FrameGt& gt : frames) {
      dump.frame_ids.push_back(gt.id.frame);
      for (int64_t s = 0; s < dump.slots; ++s) {
        std::vector<float> feature(static_cast<size_t>(size), 0.0f);
        if (s >= static_cast<int64_t>(gt.instances.size())) {
          dump.class_ids.push_back(-1);
          dump.boxes.insert(dump.boxes.end(), {0, 0, 0, 0});
          dump.features.insert(dump.features.end(), feature.begin(), feature.end());
          continue;
        }
        const GtInstance& inst = gt.instances[static_cast<size_t>(s)];
        const Eigen::Vector3d t = inst.cam_from_model.translation;
        const Eigen::Vector2d c = gt.intrinsics.Project(t);
        const double h = options.box_half_size_px;
        dump.class_ids.push_back(inst.class_index);
        dump.boxes.insert(dump.boxes.end(),
                          {static_cast<float>(c.x() - h), static_cast<float>(c.y() - h),
                           static_cast<float>(c.x() + h), static_cast<float>(c.y() + h)});
        if (options.encode_pose) {
          const Eigen::Quaterniond q(inst.cam_from_model.rotation);
          feature =
              synth::EncodePoseFeature({q.w(), q.x(), q.y(), q.z()}, {t.x(), t.y(), t.z()}, size);
        } else {
          for (float& v : feature) v = normal(rng);
        }
        dump.features.insert(dump.features.end(), feature.begin(), feature.end());
      }
    }
    const std::string path = nets::FeatureDumpPath(folder, scene);
    nets::WriteFeatureDump(dump, path);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace posebench
