#include "loaders/ycbv/ycbv_dataset.h"

#include <algorithm>
#include <filesystem>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "loaders/dataset/dataset.h"
#include "loaders/mat/mat_file.h"
#include "loaders/models/point_set.h"
#include "loaders/ycbv/ycbv_meta.h"

namespace posebench {
namespace {

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

bool IsFile(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

// Everything is read when opened except frames and models, which are read on demand; the
// object holds no mutable state, so const methods are thread-safe.
class YcbvDataset : public Dataset {
 public:
  YcbvDataset(std::string root, ObjectClasses classes, std::vector<FrameId> keyframes,
              RotationMode rotations)
      : root_(std::move(root)),
        classes_(std::move(classes)),
        keyframes_(std::move(keyframes)),
        rotations_(rotations) {}

  const std::string& root() const override { return root_; }
  const char* layout() const override { return "ycbv"; }
  const ObjectClasses& classes() const override { return classes_; }
  std::vector<FrameId> DefaultFrames() const override { return keyframes_; }
  std::vector<FrameId> KeyframeList() const override { return keyframes_; }
  std::string KeyframeListPath() const override { return root_ + "/image_sets/keyframe.txt"; }

  std::string AnnotationPath(const FrameId& id) const override {
    return YcbvFramePath(root_, id, "-meta.mat");
  }
  bool HasFrame(const FrameId& id) const override { return IsFile(AnnotationPath(id)); }
  std::vector<int> FrameNumbers(int scene) const override {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(AnnotationPath({scene, 0})).parent_path();
    std::vector<int> numbers;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      // FFFFFF-meta.mat: six digits, as YcbvFramePath names them.
      constexpr std::string_view kSuffix = "-meta.mat";
      if (name.size() != 6 + kSuffix.size() || name.compare(6, kSuffix.size(), kSuffix) != 0) {
        continue;
      }
      if (!std::all_of(name.begin(), name.begin() + 6, [](char c) { return c >= '0' && c <= '9'; }))
        continue;
      if (!it->is_regular_file(ec)) continue;
      numbers.push_back(std::stoi(name.substr(0, 6)));
    }
    std::sort(numbers.begin(), numbers.end());
    return numbers;
  }

  FrameGt LoadFrameGt(const FrameId& id) const override {
    MatFile file = MatFile::Open(AnnotationPath(id));
    return FrameGtFromFile(file, id);
  }
  std::optional<FrameGt> LoadFrameGtIfPresent(const FrameId& id) const override {
    std::optional<MatFile> file = MatFile::OpenIfPresent(AnnotationPath(id));
    if (!file) return std::nullopt;
    return FrameGtFromFile(*file, id);
  }

  std::vector<Eigen::Vector3d> LoadModelPoints(int class_index) const override {
    return ReadPointsXyz(ModelPath(class_index));
  }

  std::string ModelPath(int class_index) const override {
    if (!classes_.IsValidIndex(class_index)) {
      throw InputError(
          root_, "",
          fmt::format("no model for class {}: expected 1..{}", class_index, classes_.size()));
    }
    return YcbvPointsPath(root_, classes_.Name(class_index));
  }

 private:
  FrameGt FrameGtFromFile(MatFile& file, const FrameId& id) const {
    return FrameGtFromYcbvMeta(ReadYcbvMeta(file), id, file.path(), classes_.size(), rotations_);
  }

  std::string root_;
  ObjectClasses classes_;
  std::vector<FrameId> keyframes_;
  RotationMode rotations_;
};

}  // namespace

std::string YcbvFramePath(const std::string& root, const FrameId& id, std::string_view suffix) {
  return fmt::format("{}/data/{}{}", root, id.ToString(), suffix);
}

std::string YcbvPointsPath(const std::string& root, std::string_view object_name) {
  return fmt::format("{}/models/{}/points.xyz", root, object_name);
}

std::unique_ptr<Dataset> OpenYcbvDataset(const std::string& root, RotationMode rotations) {
  if (!IsDirectory(root)) {
    throw InputError(root, "", "expected a YCB-Video dataset folder, but it does not exist");
  }
  std::vector<std::string> missing;
  for (const char* sub : {"data", "models"}) {
    if (!IsDirectory(root + "/" + sub)) missing.push_back(root + "/" + sub + "/");
  }
  const std::string keyframe_path = root + "/image_sets/keyframe.txt";
  if (!IsFile(keyframe_path)) missing.push_back(keyframe_path);
  if (!missing.empty()) {
    throw InputError(root, "",
                     fmt::format("expected the YCB-Video layout (data/, models/, "
                                 "image_sets/keyframe.txt), missing: {}",
                                 fmt::join(missing, ", ")));
  }
  const std::string classes_in_root = root + "/classes.txt";
  const std::string classes_in_sets = root + "/image_sets/classes.txt";
  std::string classes_path;
  if (IsFile(classes_in_root)) {
    classes_path = classes_in_root;
  } else if (IsFile(classes_in_sets)) {
    classes_path = classes_in_sets;
  } else {
    throw InputError(root, "",
                     fmt::format("expected classes.txt (line k = name of class k), looked at {} "
                                 "and {}",
                                 classes_in_root, classes_in_sets));
  }
  ObjectClasses classes = ObjectClasses::Read(classes_path);
  if (classes.size() == 0) throw InputError(classes_path, "", "expected class names, got none");
  return std::make_unique<YcbvDataset>(root, std::move(classes), ReadFrameList(keyframe_path),
                                       rotations);
}

}  // namespace posebench
