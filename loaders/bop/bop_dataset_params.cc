#include "loaders/bop/bop_dataset_params.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace posebench {
namespace {

std::vector<int> Range(int first, int end) {  // Python's list(range(first, end))
  std::vector<int> ids;
  for (int i = first; i < end; ++i) ids.push_back(i);
  return ids;
}

struct SplitType {
  const char* name;  // "" : the split has no type (split_type None)
  int width;
  int height;
};

struct Entry {
  const char* name;
  std::vector<int> obj_ids;
  std::vector<int> test_scene_ids;
  std::vector<SplitType> types;  // the first is the default (split_type None)
  const char* depth_ext;
};

// dataset_params.py get_model_params obj_ids and get_split_params for split "test".
const std::vector<Entry>& Entries() {
  static const std::vector<Entry> kEntries = {
      {"lm", Range(1, 16), Range(1, 16), {{"", 640, 480}}, ".png"},
      {"lmo", {1, 5, 6, 8, 9, 10, 11, 12}, {2}, {{"", 640, 480}}, ".png"},
      // T-LESS: "Use images from the Primesense sensor by default."
      {"tless",
       Range(1, 31),
       Range(1, 21),
       {{"primesense", 720, 540}, {"kinect", 720, 540}, {"canon", 2560, 1920}},
       ".png"},
      {"tudl", Range(1, 4), Range(1, 4), {{"", 640, 480}}, ".png"},
      {"tyol", Range(1, 22), Range(1, 22), {{"", 640, 480}}, ".png"},
      {"ruapc", Range(1, 15), Range(1, 15), {{"", 640, 480}}, ".png"},
      {"icmi", Range(1, 7), Range(1, 7), {{"", 640, 480}}, ".png"},
      {"icbin", Range(1, 3), Range(1, 4), {{"", 640, 480}}, ".png"},
      // MVTec ITODD: gray and depth images in TIFF.
      {"itodd", Range(1, 29), {1}, {{"", 1280, 960}}, ".tif"},
      // HomebrewedDB, the full dataset ("hb"): Primesense by default.
      {"hb",
       Range(1, 34),
       Range(1, 14),
       {{"primesense", 640, 480}, {"kinect", 1920, 1080}},
       ".png"},
      {"ycbv", Range(1, 22), Range(48, 60), {{"", 640, 480}}, ".png"},
      {"hope", Range(1, 29), Range(1, 41), {{"", 1920, 1080}}, ".png"},
  };
  return kEntries;
}

}  // namespace

std::string BopDatasetParams::SplitFolder() const {
  return split_type.empty() ? split : split + "_" + split_type;
}

std::optional<BopDatasetParams> FindBopDatasetParams(std::string_view name,
                                                     std::string_view split_type) {
  for (const Entry& e : Entries()) {
    if (name != e.name) continue;
    for (const SplitType& type : e.types) {
      if (!split_type.empty() && split_type != type.name) continue;
      BopDatasetParams p;
      p.name = e.name;
      p.split = "test";
      p.split_type = type.name;
      p.im_width = type.width;
      p.im_height = type.height;
      p.obj_ids = e.obj_ids;
      p.scene_ids = e.test_scene_ids;
      p.depth_ext = e.depth_ext;
      return p;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

const std::vector<std::string>& KnownBopDatasets() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const Entry& e : Entries()) names.emplace_back(e.name);
    return names;
  }();
  return kNames;
}

std::string BopDatasetFolderName(const std::string& root) {
  const std::filesystem::path path = std::filesystem::path(root).lexically_normal();
  std::string name = path.filename().string();
  if (name.empty()) name = path.parent_path().filename().string();
  return name;
}

ObjectClasses BopObjectClasses(const std::string& dataset_name, int max_obj_id) {
  std::vector<std::string> names;
  for (int id = 1; id <= max_obj_id; ++id) {
    names.push_back(dataset_name == "ycbv" && id <= static_cast<int>(kYcbvClassNames.size())
                        ? std::string(kYcbvClassNames[static_cast<size_t>(id - 1)])
                        : fmt::format("obj_{:06d}", id));
  }
  return ObjectClasses(std::move(names));
}

std::vector<int> BopModelFileObjIds(const std::string& models_dir) {
  namespace fs = std::filesystem;
  std::vector<int> ids;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(models_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != 14 || name.rfind("obj_", 0) != 0 || name.substr(10) != ".ply") continue;
    int id = 0;
    bool digits = true;
    for (size_t i = 4; i < 10; ++i) {
      digits = digits && name[i] >= '0' && name[i] <= '9';
      id = id * 10 + (name[i] - '0');
    }
    if (digits) ids.push_back(id);
  }
  if (ec) throw InputError(models_dir, "", "cannot list folder: " + ec.message());
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::optional<std::pair<int, int>> BopImageSizeFromFiles(const std::string& root,
                                                         const std::string& split,
                                                         const FrameId& id) {
  namespace fs = std::filesystem;
  for (const char* folder : {"depth", "rgb", "gray"}) {
    const fs::path path = fs::path(root) / split / fmt::format("{:06d}", id.scene) / folder /
                          fmt::format("{:06d}.png", id.frame);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) continue;
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 24> b{};
    in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
    static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P',  'N',  'G',
                                                                '\r', '\n', 0x1a, '\n'};
    if (!in || !std::equal(kSignature.begin(), kSignature.end(), b.begin()) || b[12] != 'I' ||
        b[13] != 'H' || b[14] != 'D' || b[15] != 'R') {
      throw InputError(path.string(), "",
                       "expected a PNG image (signature and IHDR chunk) to read the image size");
    }
    const auto be32 = [&](size_t at) {
      return (static_cast<uint32_t>(b[at]) << 24) | (static_cast<uint32_t>(b[at + 1]) << 16) |
             (static_cast<uint32_t>(b[at + 2]) << 8) | static_cast<uint32_t>(b[at + 3]);
    };
    const uint32_t width = be32(16), height = be32(20);
    if (width == 0 || height == 0 || width > (1u << 30) || height > (1u << 30)) {
      throw InputError(path.string(), "IHDR",
                       fmt::format("expected an image size > 0, got {}x{}", width, height));
    }
    return std::make_pair(static_cast<int>(width), static_cast<int>(height));
  }
  return std::nullopt;
}

}  // namespace posebench
