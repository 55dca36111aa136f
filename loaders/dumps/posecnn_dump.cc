// PoseCNN RSS2018 result files (OpenPoseCnnDump, loaders/dumps/result_dump.h).
#include "loaders/dumps/posecnn_dump.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"

namespace posebench {

KeyframeIndex::KeyframeIndex(const std::vector<FrameId>& keyframes, std::string source)
    : source_(std::move(source)) {
  for (size_t i = 0; i < keyframes.size(); ++i) index_.emplace(keyframes[i], i);
}

std::string KeyframeIndex::NotListedMessage(const FrameId& id) const {
  return fmt::format(
      "frame {} is not in the keyframe list {} ({} frames), whose 0-based positions name this "
      "dump's files, so the dump cannot hold it",
      id.ToString(), source_, index_.size());
}

std::optional<size_t> KeyframeIndex::Find(const FrameId& id) const {
  const auto it = index_.find(id);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

size_t KeyframeIndex::Get(const FrameId& id, const std::string& what) const {
  const std::optional<size_t> i = Find(id);
  if (!i) {
    throw InputError(what, "", NotListedMessage(id));
  }
  return *i;
}

std::vector<PoseCnnRoi> ReadPoseCnnRois(MatFile& file) {
  const MatArray rois = file.ReadNumeric("rois");
  if (rois.numel() == 0) return {};
  if (!rois.Matches({kAnyDim, 7}) ||
      (rois.mat_class != MatClass::kSingle && rois.mat_class != MatClass::kDouble)) {
    throw InputError(file.path(), "variable 'rois'",
                     fmt::format("expected Nx7 single or double [batch, cls, x1, y1, x2, y2, "
                                 "score], got {} {}",
                                 rois.DimsString(), MatClassName(rois.mat_class)));
  }
  std::vector<PoseCnnRoi> out;
  for (size_t r = 0; r < rois.dim(0); ++r) {
    const double cls = rois.At(r, 1);
    const double score = rois.At(r, 6);
    if (!std::isfinite(cls) || cls < 1 || cls != std::floor(cls) || cls > 1e6) {
      throw InputError(
          file.path(), fmt::format("variable 'rois' row {}", r + 1),
          fmt::format("expected an integer class index >= 1 in column 2, got {}", cls));
    }
    if (!std::isfinite(score)) {
      throw InputError(file.path(), fmt::format("variable 'rois' row {}", r + 1),
                       fmt::format("expected a finite score in column 7, got {}", score));
    }
    out.push_back({static_cast<int>(cls), score});
  }
  return out;
}

FrameEstimates EstimatesFromRois(const FrameId& id, const std::string& path,
                                 const std::vector<PoseCnnRoi>& rois,
                                 const std::vector<PoseOrDefect>& poses) {
  POSEBENCH_CHECK(rois.size() == poses.size());
  FrameEstimates out;
  out.id = id;
  for (size_t r = 0; r < rois.size(); ++r) {
    Estimate e;
    e.class_index = rois[r].class_index;
    e.score = rois[r].score;
    e.pose = poses[r];
    e.origin = fmt::format("{} row {}", path, r + 1);
    out.estimates.push_back(std::move(e));
  }
  return out;
}

std::string KeyframeFileDump::PathFor(const FrameId& id) const {
  const std::optional<size_t> i = index_.Find(id);
  return i ? fmt::format("{}/{:0{}d}.mat", dir_, *i, digits_) : std::string();
}

std::string KeyframeFileDump::MissingReason(const FrameId& id) const {
  return index_.Find(id) ? std::string() : index_.NotListedMessage(id);
}

bool KeyframeFileDump::Has(const FrameId& id) const {
  const std::string path = PathFor(id);
  std::error_code ec;
  return !path.empty() && std::filesystem::is_regular_file(path, ec);
}

FrameEstimates KeyframeFileDump::Read(const FrameId& id) const {
  IndexOf(id);
  MatFile file = MatFile::Open(PathFor(id));
  return ReadFile(file, id);
}

std::optional<FrameEstimates> KeyframeFileDump::ReadIfPresent(const FrameId& id) const {
  const std::string path = PathFor(id);
  if (path.empty()) return std::nullopt;
  std::optional<MatFile> file = MatFile::OpenIfPresent(path);
  if (!file) return std::nullopt;
  return ReadFile(*file, id);
}

std::vector<PoseOrDefect> ReadQuaternionPoseRows(MatFile& file, const std::string& name,
                                                 size_t rows, const std::string& rows_source) {
  const MatArray poses = file.ReadNumeric(name);
  const bool class_ok =
      poses.mat_class == MatClass::kSingle || poses.mat_class == MatClass::kDouble;
  const bool shape_ok =
      (rows == 0 && poses.numel() == 0) || poses.Matches({static_cast<long>(rows), 7});
  if (!class_ok || !shape_ok) {
    throw InputError(
        file.path(), fmt::format("variable '{}'", name),
        fmt::format("expected {}x7 single or double [qw qx qy qz tx ty tz] ({} "
                    "row(s), as {}), got {} {}",
                    rows, rows, rows_source, poses.DimsString(), MatClassName(poses.mat_class)));
  }
  std::vector<PoseOrDefect> out;
  for (size_t r = 0; r < rows; ++r) {
    const std::array<double, 4> q = {poses.At(r, 0), poses.At(r, 1), poses.At(r, 2),
                                     poses.At(r, 3)};
    out.push_back(
        Rigid3FromQuaternion(q, Eigen::Vector3d(poses.At(r, 4), poses.At(r, 5), poses.At(r, 6))));
  }
  return out;
}

namespace {

class PoseCnnDump : public KeyframeFileDump {
 public:
  PoseCnnDump(std::string dir, std::string variable, const std::vector<FrameId>& keyframes,
              std::string keyframe_list)
      : KeyframeFileDump(std::move(dir), 6, keyframes, std::move(keyframe_list)),
        variable_(std::move(variable)) {}

 protected:
  FrameEstimates ReadFile(MatFile& file, const FrameId& id) const override {
    const std::vector<PoseCnnRoi> rois = ReadPoseCnnRois(file);
    const std::vector<PoseOrDefect> poses =
        ReadQuaternionPoseRows(file, variable_, rois.size(), "variable 'rois' has");
    return EstimatesFromRois(id, file.path(), rois, poses);
  }

 private:
  std::string variable_;
};

}  // namespace

const std::vector<std::string>& PoseCnnVariables() {
  static const std::vector<std::string> variables = {"poses", "poses_icp", "poses_refined"};
  return variables;
}

bool IsPoseCnnVariable(const std::string& name) {
  const std::vector<std::string>& v = PoseCnnVariables();
  return std::find(v.begin(), v.end(), name) != v.end();
}

std::unique_ptr<ResultDump> OpenPoseCnnDump(const std::string& dir, const std::string& variable,
                                            std::vector<FrameId> keyframes,
                                            const std::string& keyframe_list) {
  if (!IsPoseCnnVariable(variable)) {
    throw InputError(dir, "",
                     UnknownChoiceMessage("PoseCNN variable", variable, PoseCnnVariables()));
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(dir, "", "expected a folder of PoseCNN result files NNNNNN.mat");
  }
  return std::make_unique<PoseCnnDump>(dir, variable, keyframes, keyframe_list);
}

}  // namespace posebench
