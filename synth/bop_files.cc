#include "synth/bop_files.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_output.h"
#include "core/object_classes.h"
#include "core/text.h"
#include "loaders/bop/bop_dataset_params.h"
#include "metrics/depth_render.h"
#include "metrics/diameter.h"
#include "metrics/vsd.h"

namespace posebench::synth {
namespace {

std::string Join(const std::string& root, const std::string& path) {
  return (std::filesystem::path(root) / path).string();
}

void WriteDepthPng(const cv::Mat& depth, const std::string& path, const std::string& ext) {
  std::vector<uchar> bytes;
  if (!cv::imencode(ext, depth, bytes)) {
    throw InputError(path, "", "cannot encode the depth image as " + ext);
  }
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}

// misc.calc_2d_bbox of a mask's pixels: [x, y, w, h] with w = x_max - x_min (no +1).
nlohmann::ordered_json Bbox(const PixelRect& r) {
  if (r.empty()) return {-1, -1, -1, -1};
  return {r.x1, r.y1, r.x2 - r.x1, r.y2 - r.y1};
}

// The PLY vertices of a model: the mesh in millimetres, rounded to float (property float).
std::vector<float> VerticesMm(const TriangleMesh& mesh) {
  std::vector<float> v;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    for (int k = 0; k < 3; ++k) v.push_back(static_cast<float>(p[k] * 1000.0));
  }
  return v;
}

nlohmann::ordered_json RotationJson(const Eigen::Matrix3d& r) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) {
      j.push_back(i < 3 && k < 3 ? r(i, k) : (i == 3 && k == 3 ? 1.0 : 0.0));
    }
  }
  return j;
}

}  // namespace

int BopLayout::ObjId(int class_index) const {
  if (class_index < 1 || class_index > static_cast<int>(obj_ids.size())) return 0;
  return obj_ids[static_cast<size_t>(class_index - 1)];
}

int BopLayout::SceneId(int synth_scene) const {
  if (scene_ids.empty()) return synth_scene;
  const int s = synth_scene - first_scene;
  POSEBENCH_CHECK(s >= 0 && s < static_cast<int>(scene_ids.size()));
  return scene_ids[static_cast<size_t>(s)];
}

Intrinsics BopLayout::Camera(const Intrinsics& k) const {
  return Intrinsics{k.fx, k.fy, k.cx + 0.5 * (width - kImageWidth),
                    k.cy + 0.5 * (height - kImageHeight)};
}

BopLayout BopLayout::For(const std::string& dataset) {
  BopLayout layout;
  const int classes = static_cast<int>(kYcbvClassNames.size());
  if (dataset.empty() || dataset == "ycbv") {
    for (int c = 1; c <= classes; ++c) layout.obj_ids.push_back(c);
    if (dataset.empty()) return layout;
  }
  const std::optional<BopDatasetParams> params = FindBopDatasetParams(dataset);
  if (!params) {
    throw UsageError("--bop-dataset: " +
                     UnknownChoiceMessage("BOP dataset", dataset, KnownBopDatasets()));
  }
  layout.dataset = params->name;
  layout.folder = params->name;
  layout.split = params->SplitFolder();
  layout.width = params->im_width;
  layout.height = params->im_height;
  layout.depth_ext = params->depth_ext;
  if (dataset != "ycbv") {
    layout.scene_ids = params->scene_ids;
    const std::vector<int>& ids = params->obj_ids;
    for (int c = 1; c <= classes; ++c) {
      layout.obj_ids.push_back(c <= static_cast<int>(ids.size()) ? ids[ids.size() - c] : 0);
    }
  }
  return layout;
}

BopFrame WriteBopFrame(const FrameView& view, const std::vector<TriangleMesh>& shapes,
                       const std::string& root, const BopLayout& layout) {
  const Intrinsics k = layout.Camera(view.intrinsics);
  const int w = layout.width, h = layout.height;
  thread_local std::unique_ptr<DepthRenderer> scene_r, large_r;
  if (!scene_r || scene_r->width() != w || scene_r->height() != h) {
    scene_r = std::make_unique<DepthRenderer>(w, h);
    large_r = std::make_unique<DepthRenderer>(3 * w, 3 * h);
  }
  // The test image's depth: every instance and the table, millimetres.
  scene_r->Clear();
  for (const InstanceView& inst : view.instances) {
    const TriangleMesh& mesh = shapes[inst.class_index - 1];
    scene_r->Draw(mesh.vertices, mesh.faces, inst.cam_from_model, k, 1000.0);
  }
  scene_r->Draw(TableMesh().vertices, TableMesh().faces, view.cam_from_world, k, 1000.0);
  cv::Mat png(h, w, CV_16UC1);
  std::vector<float> depth_mm(static_cast<size_t>(w) * h);  // as bop_toolkit reads it back
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      // inout.save_depth: np.round (half to even) of depth / depth_scale, as uint16.
      const double v = std::nearbyint(scene_r->depth()[i] / kBopDepthScale);
      const uint16_t u = static_cast<uint16_t>(std::clamp(v, 0.0, 65535.0));
      png.at<uint16_t>(y, x) = u;
      // inout.load_depth (float32) times depth_scale, in float32.
      depth_mm[i] = static_cast<float>(u) * static_cast<float>(kBopDepthScale);
    }
  }
  const int scene_id = layout.SceneId(view.id.scene);
  WriteDepthPng(png,
                Join(root, fmt::format("{}/{}/{:06d}/depth/{:06d}{}", layout.folder, layout.split,
                                       scene_id, view.id.frame, layout.depth_ext)),
                layout.depth_ext);

  BopFrame f;
  f.scene_id = scene_id;
  f.im_id = view.id.frame;
  f.camera = {{"cam_K", {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}},
              {"depth_scale", kBopDepthScale}};
  f.gt = nlohmann::ordered_json::array();
  f.gt_info = nlohmann::ordered_json::array();
  const DepthImageView test{depth_mm.data(), w, h};
  std::vector<float> crop(static_cast<size_t>(w) * h);
  for (const InstanceView& inst : view.instances) {
    const int obj_id = layout.ObjId(inst.class_index);
    if (obj_id == 0) continue;  // not an object of the dataset: clutter in the depth image
    const Rigid3& pose = inst.cam_from_model;
    nlohmann::ordered_json r = nlohmann::ordered_json::array();
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c) r.push_back(pose.rotation(i, c));
    }
    const Eigen::Vector3d t = pose.translation * 1000.0;
    f.gt.push_back({{"cam_R_m2c", r}, {"cam_t_m2c", {t.x(), t.y(), t.z()}}, {"obj_id", obj_id}});
    // calc_gt_info.py: the instance alone in an image three times as large, the image in its
    // middle (cx + w, cy + h), so that px_count_all counts what the border truncates too.
    const TriangleMesh& mesh = shapes[inst.class_index - 1];
    const Intrinsics large_k{k.fx, k.fy, k.cx + w, k.cy + h};
    const PixelRect large_box = large_r->Render(mesh.vertices, mesh.faces, pose, large_k, 1000.0);
    int64_t px_count_all = 0;
    PixelRect bbox_obj;
    for (int y = large_box.y1; y <= large_box.y2; ++y) {
      for (int x = large_box.x1; x <= large_box.x2; ++x) {
        if (large_r->depth()[static_cast<size_t>(y) * 3 * w + x] == 0.0f) continue;
        ++px_count_all;
        bbox_obj.Add(x - w, y - h);
      }
    }
    for (int y = 0; y < h; ++y) {
      std::copy_n(large_r->depth().data() + static_cast<size_t>(y + h) * 3 * w + w, w,
                  crop.data() + static_cast<size_t>(y) * w);
    }
    const std::vector<uint8_t> visib =
        VisibleMaskBop19({crop.data(), w, h}, test, k, kBopGtInfoDelta);
    int64_t px_count_valid = 0, px_count_visib = 0;
    PixelRect bbox_visib;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (crop[i] == 0.0f) continue;
        if (depth_mm[i] > 0.0f) ++px_count_valid;  // dist_im[obj_mask_gt] > 0
        if (visib[i]) {
          ++px_count_visib;
          bbox_visib.Add(x, y);
        }
      }
    }
    const double visib_fract =
        px_count_all > 0 ? static_cast<double>(px_count_visib) / static_cast<double>(px_count_all)
                         : 0.0;
    // calc_gt_info.py writes bbox_obj only when something is visible.
    f.gt_info.push_back({{"bbox_obj", Bbox(px_count_visib > 0 ? bbox_obj : PixelRect())},
                         {"bbox_visib", Bbox(bbox_visib)},
                         {"px_count_all", px_count_all},
                         {"px_count_valid", px_count_valid},
                         {"px_count_visib", px_count_visib},
                         {"visib_fract", visib_fract}});
    if (visib_fract >= kBopMinVisibFract &&
        std::find(f.target_obj_ids.begin(), f.target_obj_ids.end(), obj_id) ==
            f.target_obj_ids.end()) {
      f.target_obj_ids.push_back(obj_id);
    }
  }
  return f;
}

nlohmann::ordered_json BopModelInfoJson(int class_index,
                                        const std::vector<Eigen::Vector3d>& vertices_mm) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& p : vertices_mm) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d size = hi - lo;
  nlohmann::ordered_json j = {{"diameter", ModelDiameter(vertices_mm)},
                              {"min_x", lo.x()},
                              {"min_y", lo.y()},
                              {"min_z", lo.z()},
                              {"size_x", size.x()},
                              {"size_y", size.y()},
                              {"size_z", size.z()}};
  // 180 deg about x, y, z.
  const auto about = [](int axis) {
    Eigen::Vector3d d = -Eigen::Vector3d::Ones();
    d[axis] = 1;
    return RotationJson(d.asDiagonal().toDenseMatrix());
  };
  switch (class_index) {
    case 13:  // the bowl: a body of revolution about z (centred on its bounding box)
      j["symmetries_continuous"] = {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}};
      break;
    case 16:
    case 21:  // cuboids: 180 deg about each axis
      j["symmetries_discrete"] = {about(0), about(1), about(2)};
      break;
    case 19:
    case 20:  // the clamps: 180 deg about x (mirror-symmetric in y, flat in z)
      j["symmetries_discrete"] = {about(0)};
      break;
    default:
      break;
  }
  return j;
}

void WriteBopFiles(const std::vector<BopFrame>& frames, const std::vector<TriangleMesh>& shapes,
                   const std::string& root, const BopLayout& layout) {
  const std::string bop = Join(root, layout.folder);
  // Scene files: im_id keys in ascending order (frames of a scene come in frame order).
  std::map<int, std::array<nlohmann::ordered_json, 3>> scenes;
  nlohmann::ordered_json targets = nlohmann::ordered_json::array();
  for (const BopFrame& f : frames) {
    std::array<nlohmann::ordered_json, 3>& files = scenes[f.scene_id];
    const std::string key = std::to_string(f.im_id);
    files[0][key] = f.gt;
    files[1][key] = f.camera;
    files[2][key] = f.gt_info;
    for (int obj_id : f.target_obj_ids) {
      targets.push_back(
          {{"im_id", f.im_id}, {"inst_count", 1}, {"obj_id", obj_id}, {"scene_id", f.scene_id}});
    }
  }
  const char* names[3] = {"scene_gt.json", "scene_camera.json", "scene_gt_info.json"};
  for (const auto& [scene_id, files] : scenes) {
    for (int i = 0; i < 3; ++i) {
      WriteFileAtomically(Join(bop, fmt::format("{}/{:06d}/{}", layout.split, scene_id, names[i])),
                          [&](std::ostream& out) { out << DumpJson(files[i], 1) << "\n"; });
    }
  }
  WriteFileAtomically(Join(bop, "test_targets_bop19.json"),
                      [&](std::ostream& out) { out << DumpJson(targets, 1) << "\n"; });

  // models_info.json keys in ascending obj_id order, as bop_toolkit writes them.
  std::map<int, int> class_of;  // obj_id -> class
  for (int c = 1; c <= static_cast<int>(shapes.size()); ++c) {
    if (layout.ObjId(c) != 0) class_of[layout.ObjId(c)] = c;
  }
  nlohmann::ordered_json info;
  for (const auto& [obj_id, c] : class_of) {
    const TriangleMesh& mesh = shapes[c - 1];
    const std::vector<float> v = VerticesMm(mesh);
    std::vector<Eigen::Vector3d> vertices_mm;
    std::string text = fmt::format(
        "ply\nformat ascii 1.0\ncomment posebench synthetic stand-in for YCB-Video class {}, "
        "millimetres\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n"
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        c, mesh.vertices.size(), mesh.faces.size());
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      text += fmt::format("{} {} {}\n", v[3 * i], v[3 * i + 1], v[3 * i + 2]);
      vertices_mm.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    }
    for (const Eigen::Vector3i& face : mesh.faces) {
      text += fmt::format("3 {} {} {}\n", face[0], face[1], face[2]);
    }
    WriteFileAtomically(Join(bop, fmt::format("models/obj_{:06d}.ply", obj_id)),
                        [&](std::ostream& out) { out << text; });
    info[std::to_string(obj_id)] = BopModelInfoJson(c, vertices_mm);
  }
  WriteFileAtomically(Join(bop, "models/models_info.json"),
                      [&](std::ostream& out) { out << DumpJson(info, 1) << "\n"; });
}

}  // namespace posebench::synth
