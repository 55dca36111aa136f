// The fuzz targets (tests/fuzz/fuzz_targets.h). Each one reads the bytes the way the command
// that reads such a file does, through the parser's stream or bytes overload, then touches what
// a command would use next (so that a parser that accepts garbage cannot hide it).
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/object_classes.h"
#include "eval/results.h"
#include "gate/gate_config.h"
#include "loaders/bop/bop_dataset.h"
#include "loaders/dataset/dataset.h"
#include "loaders/dumps/bop_csv_dump.h"
#include "loaders/dumps/posecnn_dump.h"
#include "loaders/dumps/result_dump.h"
#include "loaders/mat/mat_file.h"
#include "loaders/models/mesh.h"
#include "loaders/models/point_set.h"
#include "loaders/ycbv/box_file.h"
#include "loaders/ycbv/ycbv_meta.h"
#include "metrics/depth_render_kernels.h"
#include "nets/safetensors.h"
#include "tests/fuzz/fuzz_targets.h"

namespace posebench::fuzz {
namespace {

const FrameId kFrame{48, 1};

std::istringstream Stream(std::string_view bytes) {
  return std::istringstream(std::string(bytes), std::ios::binary);
}

const ObjectClasses& Classes() {
  static const ObjectClasses classes = ObjectClasses::Ycbv();
  return classes;
}

// Every variable through the generic MatFile API (numeric ones converted, char and cell ones as
// strings): the MAT v5 reader on whatever classes the bytes claim.
void MatAny(std::string_view bytes) {
  MatFile file = MatFile::OpenBytes(bytes, "fuzz.mat");
  for (const std::string& name : file.VariableNames()) {
    try {
      const MatClass mat_class = file.ClassOf(name);
      if (mat_class == MatClass::kChar || mat_class == MatClass::kCell) {
        file.ReadStrings(name);
      } else {
        const MatArray array = file.ReadNumeric(name);
        RequireFinite("fuzz.mat", array);
      }
    } catch (const InputError&) {
      // One bad variable: the others are still read.
    }
  }
}

void MatMeta(std::string_view bytes) {
  MatFile file = MatFile::OpenBytes(bytes, "fuzz-meta.mat");
  const YcbvMeta meta = ReadYcbvMeta(file);
  FrameGtFromYcbvMeta(meta, kFrame, file.path(), Classes().size(), RotationMode::kAsStored);
  FrameGtFromYcbvMeta(meta, kFrame, file.path(), 0, RotationMode::kNearestRotation);
  ReadYcbvCamFromWorld(file);
}

void MatPoseCnn(std::string_view bytes) {
  MatFile file = MatFile::OpenBytes(bytes, "fuzz-posecnn.mat");
  const std::vector<PoseCnnRoi> rois = ReadPoseCnnRois(file);
  for (const std::string& name : PoseCnnVariables()) {
    if (!file.Has(name)) continue;
    const std::vector<PoseOrDefect> poses =
        ReadQuaternionPoseRows(file, name, rois.size(), "variable 'rois' has");
    EstimatesFromRois(kFrame, file.path(), rois, poses);
  }
}

// DenseFusion's `poses` rows must match the PoseCNN rois of the same keyframe (another file):
// the last byte stands for that count.
void MatDenseFusion(std::string_view bytes) {
  MatFile file = MatFile::OpenBytes(bytes, "fuzz-densefusion.mat");
  const size_t rows = bytes.empty() ? 0 : static_cast<unsigned char>(bytes.back()) % 8;
  ReadQuaternionPoseRows(file, "poses", rows, "'rois' of fuzz-rois.mat has");
}

void MatVideoPose(std::string_view bytes) {
  MatFile file = MatFile::OpenBytes(bytes, "fuzz-videopose.mat");
  ReadVideoPoseFile(file, kFrame);
}

void MatPoseRbpf(std::string_view bytes) {
  MatFile file = MatFile::OpenBytes(bytes, "fuzz-poserbpf.mat");
  std::vector<int> run_classes;
  for (int c = 1; c <= Classes().size(); ++c) run_classes.push_back(c);
  ReadPoseRbpfFile(file, kFrame, run_classes, "all classes");
}

void PointsXyz(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadPointsXyz(in, "points.xyz");
}

void BoxTxt(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadBoxFile(in, "box.txt");
}

void FrameList(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadFrameList(in, "keyframe.txt");
}

void ClassesTxt(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ObjectClasses::Read(in, "classes.txt");
}

void BopCsv(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  const std::unique_ptr<ResultDump> dump = OpenBopCsvDump(in, "fuzz.csv");
  if (dump->Has(kFrame)) dump->Read(kFrame);
}

// The first byte picks the importer (the formats models come in: PLY, OBJ).
void Mesh(std::string_view bytes) {
  if (bytes.empty()) return;
  const char* hint = (static_cast<unsigned char>(bytes[0]) & 1) != 0 ? "obj" : "ply";
  std::istringstream in = Stream(bytes.substr(1));
  LoadMesh(in, hint, std::string("fuzz.") + hint);
}

void BopSceneGt(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadBopSceneGt(in, "scene_gt.json", Classes(), RotationMode::kAsStored);
}

void BopSceneCamera(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadBopSceneCamera(in, "scene_camera.json");
}

void BopModelsInfo(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadBopModelsInfo(in, "models_info.json", RotationMode::kAsStored);
}

void BopTargets(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  std::vector<int> scenes;
  for (int s = 48; s <= 59; ++s) scenes.push_back(s);
  ReadBopTargets(in, "test_targets_bop19.json", scenes, Classes());
}

void ResultsJson(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  const ResultsFile results = ReadResultsJson(in, "results.json");
  std::ostringstream out;
  WriteResultsJson(results, out);
}

void GateConfig(std::string_view bytes) {
  std::istringstream in = Stream(bytes);
  ReadGateConfig(in, "gate.json");
}

void Safetensors(std::string_view bytes) {
  const nets::SafetensorsFile file = nets::SafetensorsFile::Parse(std::string(bytes), "fuzz.st");
  for (const std::string& key : file.keys()) {
    const nets::DType dtype = file.Get(key).dtype;
    try {
      if (dtype == nets::DType::kF32) file.Float32(key, file.Get(key).shape);
      if (dtype == nets::DType::kF64) file.Float64(key, file.Get(key).shape);
      if (dtype == nets::DType::kI64) file.Int64(key, file.Get(key).shape);
    } catch (const InputError&) {
      // One bad tensor: the others are still read.
    }
  }
}

// Not a parser: the renderer's two versions (metrics/depth_render_kernels.h) on vertices and
// faces read from the bytes must project the same vertices, draw the same image and bounds and
// report the same first bad face, without a crash; the AVX2 version's drawing out of the faces'
// order rests on bounds of its vertices (depth_render_groups_avx2.inc) that this looks for a
// counterexample to. Bytes: width, height, back-face sign and depth scale, a vertex count, each
// vertex from 4 bytes (a mode and u, v, z on a grid a little larger than the image; mode 250 and
// up: 24 bytes of raw doubles), then the faces, 3 bytes each (255: an index out of range). The
// mode byte also picks what the image holds before (mode / 24: cleared, or a quarter of its
// pixels a depth, -0, +inf, NaN, -inf, a negative value, or a mix).
void DepthRender(std::string_view bytes) {
  namespace k = depth_render_kernels;
  if (bytes.size() < 4) return;
  size_t pos = 0;
  const auto next = [&]() -> uint8_t {
    return pos < bytes.size() ? static_cast<uint8_t>(bytes[pos++]) : uint8_t{0};
  };
  const int width = 1 + next() % 40, height = 1 + next() % 30;
  const uint8_t mode = next();
  static constexpr double kScales[] = {1000.0, 1.0, 1e-3, -1.0, 1e30, 1e-300, 0.0, 1e300};
  const double back_sign = static_cast<double>(mode % 3) - 1.0;
  const double depth_scale = kScales[(mode / 3) % 8];
  const size_t n = 1 + next() % 64;
  std::vector<double> xyz;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t m = next();
    if (m >= 250 && pos + 24 <= bytes.size()) {
      double raw[3];
      std::memcpy(raw, bytes.data() + pos, sizeof(raw));
      pos += sizeof(raw);
      xyz.insert(xyz.end(), raw, raw + 3);
      continue;
    }
    const double u = -6 + next() * (width + 12) / 255.0, v = -6 + next() * (height + 12) / 255.0;
    const double z = m % 16 == 0 ? -0.5 : 0.2 + next() / 32.0;
    xyz.insert(xyz.end(), {(u + 0.5) * z, (v + 0.5) * z, z});
  }
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {0, 0, 0};
  std::vector<k::ProjectedVertex> verts(n), verts_avx2(n);
  const bool front =
      k::ProjectPortable(xyz.data(), n, r, t, 1, 1, 0, 0, width, height, verts.data());
  if (k::HasAvx2()) {
    const bool front_avx2 =
        k::ProjectAvx2(xyz.data(), n, r, t, 1, 1, 0, 0, width, height, verts_avx2.data());
    POSEBENCH_CHECK(front == front_avx2 &&
                    std::memcmp(verts.data(), verts_avx2.data(), n * sizeof(verts[0])) == 0);
  }
  std::vector<int> faces;
  while (pos < bytes.size()) {
    const uint8_t b = next();
    faces.push_back(b == 255 ? static_cast<int>(n) : static_cast<int>(b % n));
  }
  const size_t n_faces = faces.size() / 3;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  // The image the faces are drawn into (Draw adds to it): cleared, or holding depths and values a
  // cleared image never holds, which the AVX2 version's +inf for an empty pixel must respect.
  std::vector<float> image(pixels, 0.0f);
  const int fill = mode / 24;  // 0 .. 10
  if (fill >= 3) {
    const float inf = std::numeric_limits<float>::infinity();
    const float specials[] = {0.0f, 1.5f,  -0.0f, inf, std::numeric_limits<float>::quiet_NaN(),
                              -inf, -3.0f, 0.0f};
    for (size_t i = 0; i < pixels; ++i) {
      const uint32_t h = static_cast<uint32_t>(i * 2654435761u + static_cast<uint32_t>(mode));
      if ((h >> 28) >= 4) continue;  // a quarter of the pixels
      image[i] = fill <= 7 ? specials[fill - 2] : specials[(h >> 8) % 8];
    }
  }
  std::vector<float> image_avx2 = image;
  int box[4] = {0, 0, -1, -1}, box_avx2[4] = {0, 0, -1, -1};
  // A cleared image is said to be one (all_zero) in half the modes: the AVX2 version then fills
  // it without reading it first.
  const bool all_zero = fill < 3 && (mode & 1) != 0;
  const long bad =
      k::DrawFacesPortable(verts.data(), static_cast<int>(n), faces.data(), n_faces, back_sign,
                           depth_scale, image.data(), width, height, box, all_zero);
  if (!k::HasAvx2()) return;
  const long bad_avx2 =
      k::DrawFacesAvx2(verts.data(), static_cast<int>(n), faces.data(), n_faces, back_sign,
                       depth_scale, image_avx2.data(), width, height, box_avx2, all_zero);
  POSEBENCH_CHECK(bad == bad_avx2 && std::memcmp(box, box_avx2, sizeof(box)) == 0 &&
                  std::memcmp(image.data(), image_avx2.data(), pixels * sizeof(float)) == 0);
}

constexpr Target kTargets[] = {
    {"mat_any", "MatFile (the MAT v5 reader): every variable", MatAny},
    {"mat_meta", "ReadYcbvMeta, FrameGtFromYcbvMeta, ReadYcbvCamFromWorld", MatMeta},
    {"mat_posecnn", "ReadPoseCnnRois, ReadQuaternionPoseRows (PoseCNN)", MatPoseCnn},
    {"mat_densefusion", "ReadQuaternionPoseRows (DenseFusion poses)", MatDenseFusion},
    {"mat_videopose", "ReadVideoPoseFile (VideoPose)", MatVideoPose},
    {"mat_poserbpf", "ReadPoseRbpfFile (PoseRBPF per-frame .mat)", MatPoseRbpf},
    {"points_xyz", "ReadPointsXyz", PointsXyz},
    {"box_txt", "ReadBoxFile", BoxTxt},
    {"frame_list", "ReadFrameList", FrameList},
    {"classes_txt", "ObjectClasses::Read", ClassesTxt},
    {"bop_csv", "OpenBopCsvDump (BOP19 CSV)", BopCsv},
    {"mesh", "LoadMesh from memory (assimp: PLY, OBJ)", Mesh},
    {"bop_scene_gt", "ReadBopSceneGt", BopSceneGt},
    {"bop_scene_camera", "ReadBopSceneCamera", BopSceneCamera},
    {"bop_models_info", "ReadBopModelsInfo", BopModelsInfo},
    {"bop_targets", "ReadBopTargets", BopTargets},
    {"results_json", "ReadResultsJson, WriteResultsJson", ResultsJson},
    {"gate_config", "ReadGateConfig", GateConfig},
    {"safetensors", "SafetensorsFile::Parse and typed reads", Safetensors},
    {"depth_render", "DepthRenderer's two versions agree (not a parser)", DepthRender},
};

}  // namespace

std::span<const Target> Targets() { return kTargets; }

const Target* FindTarget(std::string_view name) {
  for (const Target& t : kTargets) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

void RunTarget(const Target& target, std::string_view bytes) {
  try {
    target.run(bytes);
  } catch (const InputError&) {
    // Bad data refused with a message: the expected outcome.
  }
}

}  // namespace posebench::fuzz
