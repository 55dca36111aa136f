#include "synth/formats.h"

#include <cmath>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/object_classes.h"
#include "loaders/mat/mat_writer.h"
#include "synth/shapes.h"

namespace posebench::synth {
namespace {

constexpr int kMaxSlots = 9;
constexpr double kFactorDepth = 10000.0;

void WritePng(const cv::Mat& image, const std::string& path) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) throw InputError(path, "", "cannot encode PNG");
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace

void InitPngEncoder() {
  std::vector<uchar> bytes;
  cv::imencode(".png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)), bytes);
}

std::array<double, 7> PoseRow(const Rigid3& pose) {
  std::array<double, 4> q = QuaternionWxyzFromRotation(pose.rotation);
  if (q[0] < 0) {
    for (double& v : q) v = -v;
  }
  return {q[0], q[1], q[2], q[3], pose.translation.x(), pose.translation.y(), pose.translation.z()};
}

void WriteMeta(const FrameView& frame, const Intrinsics& intrinsics, const std::string& path) {
  const size_t n = frame.instances.size();
  std::vector<double> poses(3 * 4 * n), center(2 * n), visible(n);
  std::vector<uint8_t> classes(n);
  std::vector<int32_t> visible_pixels(n), alone_pixels(n);
  for (size_t k = 0; k < n; ++k) {
    const InstanceView& inst = frame.instances[k];
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 3; ++i) {
        poses[i + 3 * (j + 4 * k)] =
            j < 3 ? inst.cam_from_model.rotation(i, j) : inst.cam_from_model.translation[i];
      }
    }
    classes[k] = static_cast<uint8_t>(inst.class_index);
    center[k] = inst.center.x();
    center[k + n] = inst.center.y();
    visible[k] = inst.visible_fraction;
    visible_pixels[k] = static_cast<int32_t>(inst.visible_pixels);
    alone_pixels[k] = static_cast<int32_t>(inst.alone_pixels);
  }
  const Eigen::Matrix3d k_matrix = intrinsics.Matrix();
  std::vector<double> k_values(k_matrix.data(), k_matrix.data() + 9);  // Eigen is column-major
  std::vector<double> rt(12);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 3; ++i) {
      rt[i + 3 * j] =
          j < 3 ? frame.cam_from_world.rotation(i, j) : frame.cam_from_world.translation[i];
    }
  }
  // Uncompressed (the real ones are zlib-compressed; every reader accepts both): zlib's
  // per-variable set-up costs more than everything else in a -meta.mat of this size.
  MatWriter out = MatWriter::Create(path, MatCompression::kNone);
  out.WriteDouble("poses", poses, {3, 4, n});
  out.WriteUint8("cls_indexes", classes, {n, 1});
  out.WriteDouble("intrinsic_matrix", k_values, {3, 3});
  const std::vector<uint16_t> factor = {static_cast<uint16_t>(kFactorDepth)};
  out.WriteUint16("factor_depth", factor, {1, 1});
  out.WriteDouble("rotation_translation_matrix", rt, {3, 4});
  out.WriteDouble("center", center, {n, 2});
  out.WriteDouble("visible_fraction", visible, {n, 1});
  out.WriteInt32("visible_pixels", visible_pixels, {n, 1});
  out.WriteInt32("alone_pixels", alone_pixels, {n, 1});
  out.Close();
}

void WriteBoxes(const FrameView& frame, const std::string& path) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    for (const InstanceView& inst : frame.instances) {
      const Eigen::Vector4d& b = inst.projected_box;
      out << fmt::format("{} {:.2f} {:.2f} {:.2f} {:.2f}\n", kYcbvClassNames[inst.class_index - 1],
                         b[0], b[1], b[2], b[3]);
    }
  });
}

void WriteImages(const FrameView& frame, const Rasterizer& rasterizer, const std::string& prefix) {
  const int w = rasterizer.width(), h = rasterizer.height();
  cv::Mat depth(h, w, CV_16UC1), label(h, w, CV_8UC1), color(h, w, CV_8UC3);
  const Eigen::Vector3d table_color(0.55, 0.45, 0.33), background(0.12, 0.12, 0.14);
  const Intrinsics& k = frame.intrinsics;
  // The surface point under a pixel, camera frame, from its depth (the textures live on it).
  const auto x_in_cam = [&](int x, int y, double z) {
    return Eigen::Vector3d((x - k.cx) / k.fx * z, (y - k.cy) / k.fy * z, z);
  };
  std::vector<Rigid3> model_from_cam;
  for (const InstanceView& inst : frame.instances) {
    model_from_cam.push_back(inst.cam_from_model.Inverse());
  }
  const Rigid3 world_from_cam = frame.cam_from_world.Inverse();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const int id = rasterizer.ids()[i];
      const double z = rasterizer.depth()[i];
      depth.at<uint16_t>(y, x) =
          static_cast<uint16_t>(std::clamp(std::lround(z * kFactorDepth), 0L, 65535L));
      Eigen::Vector3d rgb = background;
      uint8_t cls = 0;
      if (id == kTableId) {
        // Wooden planks 10 cm wide along the world's x.
        const Eigen::Vector3d x_in_world = world_from_cam * x_in_cam(x, y, z);
        const bool plank = (static_cast<long>(std::floor(x_in_world.y() / 0.1)) & 1) != 0;
        rgb = table_color * (plank ? 0.88 : 1.0) * (0.45 + 0.55 * rasterizer.shade()[i]);
      } else if (id > 0) {
        cls = static_cast<uint8_t>(frame.instances[id - 1].class_index);
        const Eigen::Vector3d x_in_model = model_from_cam[id - 1] * x_in_cam(x, y, z);
        rgb = ShapeTexture(cls, x_in_model) * (0.25 + 0.75 * rasterizer.shade()[i]);
      }
      label.at<uint8_t>(y, x) = cls;
      color.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(std::lround(255 * rgb.z())),
                                            static_cast<uchar>(std::lround(255 * rgb.y())),
                                            static_cast<uchar>(std::lround(255 * rgb.x())));
    }
  }
  WritePng(depth, prefix + "-depth.png");
  WritePng(label, prefix + "-label.png");
  WritePng(color, prefix + "-color.png");
}

void WritePoseCnn(const PoseCnnFrame& frame, const std::string& path) {
  const size_t n = frame.poses.size();
  std::vector<float> rois(7 * n), poses(7 * n), icp(7 * n);
  for (size_t r = 0; r < n; ++r) {
    const SimEstimate& e = frame.poses[r];
    const double roi[7] = {
        0.0, static_cast<double>(e.class_index), e.box[0], e.box[1], e.box[2], e.box[3], e.score};
    const std::array<double, 7> p = PoseRow(e.cam_from_model);
    const std::array<double, 7> q = PoseRow(frame.poses_icp[r]);
    for (int c = 0; c < 7; ++c) {
      rois[r + n * c] = static_cast<float>(roi[c]);
      poses[r + n * c] = static_cast<float>(c < 4 ? p[c] * frame.quaternion_norm[r] : p[c]);
      icp[r + n * c] = static_cast<float>(q[c]);
    }
  }
  MatWriter out = MatWriter::Create(path, MatCompression::kZlib);
  out.WriteSingle("rois", rois, {n, 7});
  out.WriteSingle("poses", poses, {n, 7});
  out.WriteSingle("poses_icp", icp, {n, 7});
  out.Close();
}

void WriteDenseFusion(const std::vector<Rigid3>& poses, const std::string& path) {
  const size_t n = poses.size();
  std::vector<double> values(7 * n);
  for (size_t r = 0; r < n; ++r) {
    const std::array<double, 7> p = PoseRow(poses[r]);
    for (int c = 0; c < 7; ++c) values[r + n * c] = p[c];
  }
  MatWriter out = MatWriter::Create(path, MatCompression::kNone);
  out.WriteDouble("poses", values, {n, 7});
  out.Close();
}

void WriteVideoPose(const std::vector<FrameId>& window, const PoseCnnFrame& keyframe_posecnn,
                    const std::vector<std::vector<Rigid3>>& poses, const std::string& path) {
  const size_t t_count = window.size();
  POSEBENCH_CHECK(poses.size() == t_count);
  std::vector<double> values(t_count * kMaxSlots * 7, 0.0), posecnn(kMaxSlots * 7, 0.0),
      classes(kMaxSlots, -1.0);
  const size_t slots = t_count > 0 ? poses[0].size() : 0;
  POSEBENCH_CHECK(slots <= kMaxSlots);
  for (size_t s = 0; s < slots; ++s) {
    const SimEstimate& roi = keyframe_posecnn.poses[s];
    classes[s] = roi.class_index;
    const std::array<double, 7> p = PoseRow(roi.cam_from_model);
    for (int c = 0; c < 7; ++c) {
      // poses_posecnn holds PoseCNN's `poses` as written, float precision and quaternion norm.
      posecnn[s + kMaxSlots * c] =
          static_cast<float>(c < 4 ? p[c] * keyframe_posecnn.quaternion_norm[s] : p[c]);
    }
    for (size_t t = 0; t < t_count; ++t) {
      const std::array<double, 7> q = PoseRow(poses[t][s]);
      for (int c = 0; c < 7; ++c) values[t + t_count * (s + kMaxSlots * c)] = q[c];
    }
  }
  std::vector<std::string> names;
  for (const FrameId& id : window) names.push_back(id.ToString());
  MatWriter out = MatWriter::Create(path, MatCompression::kNone);
  out.WriteDouble("poses", values, {t_count, static_cast<size_t>(kMaxSlots), 7});
  out.WriteDouble("poses_posecnn", posecnn, {static_cast<size_t>(kMaxSlots), 7});
  out.WriteStringCell("filenames", names, {1, t_count});
  out.WriteDouble("cls_indices", classes, {1, static_cast<size_t>(kMaxSlots)});
  out.Close();
}

std::string BopCsvRows(const FrameId& id, const std::vector<SimEstimate>& estimates,
                       double time_s) {
  std::string text;
  for (const SimEstimate& e : estimates) {
    const Eigen::Matrix3d& r = e.cam_from_model.rotation;
    const Eigen::Vector3d t_mm = e.cam_from_model.translation * 1000.0;
    text += fmt::format(
        "{},{},{},{:.6f},{:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f},"
        "{:.6f} {:.6f} {:.6f},{:.3f}\n",
        id.scene, id.frame, e.class_index, e.score, r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1),
        r(1, 2), r(2, 0), r(2, 1), r(2, 2), t_mm.x(), t_mm.y(), t_mm.z(), time_s);
  }
  return text;
}

}  // namespace posebench::synth
