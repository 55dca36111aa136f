// DenseFusion-format result files (OpenDenseFusionDump, loaders/dumps/result_dump.h): DIR/%04d.mat
// with `poses` N x 7, row k belonging to row k of the PoseCNN `rois` of the same keyframe.
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "loaders/dumps/posecnn_dump.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"

namespace posebench {
namespace {

class DenseFusionDump : public KeyframeFileDump {
 public:
  DenseFusionDump(std::string dir, std::string rois_dir, const std::vector<FrameId>& keyframes,
                  std::string keyframe_list)
      : KeyframeFileDump(std::move(dir), 4, keyframes, std::move(keyframe_list)),
        rois_dir_(std::move(rois_dir)) {}

 protected:
  FrameEstimates ReadFile(MatFile& file, const FrameId& id) const override {
    const size_t i = IndexOf(id);
    const std::string rois_path = fmt::format("{}/{:06d}.mat", rois_dir_, i);
    MatFile rois_file = MatFile::Open(rois_path);
    const std::vector<PoseCnnRoi> rois = ReadPoseCnnRois(rois_file);
    const std::vector<PoseOrDefect> poses = ReadQuaternionPoseRows(
        file, "poses", rois.size(), fmt::format("'rois' of {} has", rois_path));
    return EstimatesFromRois(id, file.path(), rois, poses);
  }

 private:
  std::string rois_dir_;
};

}  // namespace

std::unique_ptr<ResultDump> OpenDenseFusionDump(const std::string& dir, const std::string& rois_dir,
                                                std::vector<FrameId> keyframes,
                                                const std::string& keyframe_list) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir, "", "expected a folder of DenseFusion-format result files NNNN.mat");
  }
  if (!std::filesystem::is_directory(rois_dir, ec)) {
    throw InputError(rois_dir, "",
                     "expected the folder of PoseCNN result files NNNNNN.mat whose 'rois' give "
                     "the DenseFusion rows their classes");
  }
  return std::make_unique<DenseFusionDump>(dir, rois_dir, keyframes, keyframe_list);
}

}  // namespace posebench
