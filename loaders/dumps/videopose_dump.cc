// VideoPose output files (OpenVideoPoseDump, loaders/dumps/result_dump.h): DIR/%04d.mat per
// keyframe with `poses` T x S x 7 (S = 9 slots; the last of the T window rows is the keyframe),
// `filenames` (the keyframe 'SSSS/FFFFFF', or one per window row, the keyframe last),
// `cls_indices` 1 x S (-1 = empty slot). `poses_posecnn` (S x 7, the input) is not read.
#include <array>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "loaders/dumps/posecnn_dump.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"

namespace posebench {

FrameEstimates ReadVideoPoseFile(MatFile& file, const FrameId& id) {
  const std::string& path = file.path();
  const std::vector<std::string> filenames = file.ReadStrings("filenames");
  const std::optional<FrameId> named =
      filenames.empty() ? std::nullopt : FrameId::Parse(filenames.back());
  if (!named || *named != id) {
    throw InputError(path, "variable 'filenames'",
                     fmt::format("expected the keyframe '{}' (last entry), got '{}'", id.ToString(),
                                 filenames.empty() ? "" : filenames.back()));
  }

  const MatArray poses =
      file.ReadNumeric("poses", {kAnyDim, kAnyDim, 7}, {MatClass::kSingle, MatClass::kDouble});
  const size_t window = poses.dim(0);
  const size_t slots = poses.dim(1);
  if (window == 0) {
    throw InputError(path, "variable 'poses'",
                     fmt::format("expected T x S x 7 with T >= 1, got {}", poses.DimsString()));
  }
  const MatArray classes = file.ReadNumeric("cls_indices");
  if (!classes.Matches({1, static_cast<long>(slots)}) &&
      !classes.Matches({static_cast<long>(slots), 1})) {
    throw InputError(path, "variable 'cls_indices'",
                     fmt::format("expected 1x{} (one class per slot of 'poses', -1 = empty), "
                                 "got {} {}",
                                 slots, classes.DimsString(), MatClassName(classes.mat_class)));
  }

  FrameEstimates out;
  out.id = id;
  for (size_t s = 0; s < slots; ++s) {
    const double cls = classes.values[s];
    if (cls == -1) continue;  // padding
    if (!std::isfinite(cls) || cls < 1 || cls != std::floor(cls) || cls > 1e6) {
      throw InputError(path, "variable 'cls_indices'",
                       fmt::format("expected an integer class index >= 1 or -1 (empty slot), "
                                   "got {} at element {}",
                                   cls, s + 1));
    }
    const size_t t = window - 1;
    const std::array<double, 4> q = {poses.At(t, s, 0), poses.At(t, s, 1), poses.At(t, s, 2),
                                     poses.At(t, s, 3)};
    Estimate e;
    e.class_index = static_cast<int>(cls);
    e.score = 1.0;
    e.pose = Rigid3FromQuaternion(
        q, Eigen::Vector3d(poses.At(t, s, 4), poses.At(t, s, 5), poses.At(t, s, 6)));
    e.origin = fmt::format("{} slot {}", path, s + 1);
    out.estimates.push_back(std::move(e));
  }
  return out;
}

namespace {

class VideoPoseDump : public KeyframeFileDump {
 public:
  VideoPoseDump(std::string dir, const std::vector<FrameId>& keyframes, std::string keyframe_list)
      : KeyframeFileDump(std::move(dir), 4, keyframes, std::move(keyframe_list)) {}

 protected:
  FrameEstimates ReadFile(MatFile& file, const FrameId& id) const override {
    return ReadVideoPoseFile(file, id);
  }
};

}  // namespace

std::unique_ptr<ResultDump> OpenVideoPoseDump(const std::string& dir,
                                              std::vector<FrameId> keyframes,
                                              const std::string& keyframe_list) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir, "", "expected a folder of VideoPose result files NNNN.mat");
  }
  return std::make_unique<VideoPoseDump>(dir, keyframes, keyframe_list);
}

}  // namespace posebench
