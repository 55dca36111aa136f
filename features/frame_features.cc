#include "features/frame_features.h"

#include <algorithm>

#include "core/error.h"
#include "loaders/images/ycbv_images.h"
#include "loaders/ycbv/ycbv_dataset.h"
#include "loaders/ycbv/ycbv_meta.h"

namespace posebench::features {

FrameFeatures ExtractFrame(FeatureExtractor& extractor, const Dataset& dataset, const FrameId& id,
                           const std::vector<RoiBox>& rois) {
  FrameFeatures out;
  out.frame_id = id.frame;
  std::vector<const RoiBox*> kept;
  for (const RoiBox& r : rois) {
    auto it = std::find_if(kept.begin(), kept.end(),
                           [&](const RoiBox* k) { return k->class_id == r.class_id; });
    if (it == kept.end()) {
      kept.push_back(&r);
    } else {
      ++out.dropped;
      if (r.score > (*it)->score) *it = &r;
    }
  }
  for (const RoiBox* r : kept) {
    out.classes.push_back(r->class_id);
    out.boxes.push_back(r->xyxy);
  }
  if (kept.empty()) return out;
  const cv::Mat color = ReadYcbvColor(YcbvFramePath(dataset.root(), id, "-color.png"));
  cv::Mat depth;
  if (extractor.options().depth) {
    const YcbvMeta meta = ReadYcbvMeta(dataset.AnnotationPath(id));
    depth = ReadYcbvDepth(YcbvFramePath(dataset.root(), id, "-depth.png"), meta.factor_depth,
                          {color.cols, color.rows});
  }
  out.features = extractor.Extract(color, depth, out.boxes, &out.shape);
  return out;
}

nets::FeatureDump AssembleDump(const std::vector<FrameFeatures>& frames,
                               const std::vector<int64_t>& shape, const std::string& backbone,
                               const std::string& box_source) {
  nets::FeatureDump dump;
  dump.feature_shape = shape;
  for (const FrameFeatures& f : frames) {
    dump.slots = std::max<int64_t>(dump.slots, static_cast<int64_t>(f.classes.size()));
  }
  const int64_t size = dump.FeatureSize();
  dump.class_ids.assign(frames.size() * static_cast<size_t>(dump.slots), -1);
  dump.boxes.assign(dump.class_ids.size() * 4, 0.0f);
  dump.features.assign(dump.class_ids.size() * static_cast<size_t>(size), 0.0f);
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameFeatures& f = frames[i];
    POSEBENCH_CHECK(i == 0 || f.frame_id > frames[i - 1].frame_id);
    POSEBENCH_CHECK(f.classes.empty() || f.shape == shape);
    dump.frame_ids.push_back(f.frame_id);
    for (size_t s = 0; s < f.classes.size(); ++s) {
      const size_t slot = i * static_cast<size_t>(dump.slots) + s;
      dump.class_ids[slot] = f.classes[s];
      std::copy(f.boxes[s].begin(), f.boxes[s].end(), dump.boxes.begin() + slot * 4);
      std::copy(f.features.begin() + static_cast<int64_t>(s) * size,
                f.features.begin() + static_cast<int64_t>(s + 1) * size,
                dump.features.begin() + static_cast<int64_t>(slot) * size);
    }
  }
  dump.metadata["backbone"] = backbone;
  dump.metadata["box_source"] = box_source;
  return dump;
}

}  // namespace posebench::features
