#include "synth/methods.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "core/error.h"
#include "synth/shapes.h"

namespace posebench::synth {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kMaxRois = 9;  // VideoPose's 9 slots; real PoseCNN keyframes have 3-9 rois

// The error models. Only spreads and rates live here; what a method scores comes out of
// evaluating the files it writes.
ErrorModel PoseCnnModel() {
  return {.translation_sigma_m = 0.012,
          .depth_factor = 2.5,
          .rotation_sigma_deg = 8.0,
          .occlusion_gain = 2.5,
          .gross_base = 0.04,
          .gross_occlusion = 0.4,
          .flip_symmetric = 0.35,
          .flip_other = 0.05,
          .miss_base = 0.01,
          .miss_occlusion = 0.6};
}
ErrorModel DenseFusionModel() {
  return {.translation_sigma_m = 0.006,
          .depth_factor = 1.5,
          .rotation_sigma_deg = 4.0,
          .occlusion_gain = 1.2,
          .gross_base = 0.02,
          .gross_occlusion = 0.15,
          .flip_symmetric = 0.3,
          .flip_other = 0.03,
          .miss_base = 0.0,
          .miss_occlusion = 0.0};
}
ErrorModel BopModel() {
  return {.translation_sigma_m = 0.005,
          .depth_factor = 3.0,
          .rotation_sigma_deg = 3.0,
          .occlusion_gain = 1.8,
          .gross_base = 0.02,
          .gross_occlusion = 0.25,
          .flip_symmetric = 0.3,
          .flip_other = 0.03,
          .miss_base = 0.005,
          .miss_occlusion = 0.4};
}

// Rotations of small objects are harder to see: sigma scales with sqrt(15 cm / extent).
double RotationDifficulty(int class_index) {
  const double extent_m = YcbvExtentMm(class_index).norm() / 1000.0;
  return std::clamp(std::sqrt(0.15 / extent_m), 0.75, 1.8);
}

double Occlusion(const InstanceView& instance) {
  return std::clamp(1.0 - instance.visible_fraction, 0.0, 1.0);
}

Eigen::Vector3d TranslationNoise(double sigma, double depth_factor, Rng& rng) {
  const double x = rng.Normal(), y = rng.Normal(), z = rng.Normal();
  return {sigma * x, sigma * y, sigma * depth_factor * z};
}

// A detection of a class that is not in the frame: a random box and pose, a low score.
SimEstimate FalsePositive(const FrameView& frame, Rng& rng) {
  std::vector<int> absent;
  for (int c = 1; c <= 21; ++c) {
    bool present = false;
    for (const InstanceView& i : frame.instances) present = present || i.class_index == c;
    if (!present) absent.push_back(c);
  }
  SimEstimate e;
  e.class_index = absent[rng.UniformInt(0, static_cast<int>(absent.size()) - 1)];
  const double w = rng.Uniform(40, 120), h = rng.Uniform(40, 120);
  const double x = rng.Uniform(20, kImageWidth - 20 - w),
               y = rng.Uniform(20, kImageHeight - 20 - h);
  e.box << x, y, x + w, y + h;
  const double depth = rng.Uniform(0.6, 1.2);
  e.cam_from_model.rotation = rng.Rotation();
  e.cam_from_model.translation =
      Eigen::Vector3d((x + w / 2 - frame.intrinsics.cx) / frame.intrinsics.fx,
                      (y + h / 2 - frame.intrinsics.cy) / frame.intrinsics.fy, 1.0) *
      depth;
  e.score = rng.Uniform(0.05, 0.35);
  e.gross = true;
  return e;
}

}  // namespace

bool IsSymmetricClass(int class_index) {
  return class_index == 13 || class_index == 16 || class_index == 19 || class_index == 20 ||
         class_index == 21;
}

Eigen::Matrix3d SymmetryFlip(int class_index, Rng& rng) {
  const auto about = [](double angle, const Eigen::Vector3d& axis) {
    return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  };
  const double pi = std::numbers::pi;
  switch (class_index) {
    case 1:
    case 4:
    case 6:
    case 13:  // bodies of revolution about z
      return about(rng.Uniform(0, 2 * pi), Eigen::Vector3d::UnitZ());
    case 5:
    case 12:  // elliptic bottles: 180 deg about z
    case 2:
    case 3:
    case 7:
    case 8:
    case 9:
    case 16:
    case 21:  // cuboids
      return about(pi, Eigen::Vector3d::UnitZ());
    case 18:  // the marker: revolution about y
      return about(rng.Uniform(0, 2 * pi), Eigen::Vector3d::UnitY());
    case 10:
    case 19:
    case 20:  // banana, clamps: mirror-symmetric in y
      return about(pi, Eigen::Vector3d::UnitX());
    case 17:  // scissors: mirror-symmetric in x
      return about(pi, Eigen::Vector3d::UnitY());
    default:
      return Eigen::Matrix3d::Identity();
  }
}

bool Detect(const InstanceView& instance, const ErrorModel& model, Rng& rng) {
  const double o = Occlusion(instance);
  const bool found = !rng.Bernoulli(model.miss_base + model.miss_occlusion * o * o * o);
  return found && instance.visible_pixels >= 30;
}

SimEstimate PerturbPose(const InstanceView& instance, int gt, const ErrorModel& model, Rng& rng) {
  const double o = Occlusion(instance);
  const double spread = 1.0 + model.occlusion_gain * o;
  SimEstimate e;
  e.gt = gt;
  e.class_index = instance.class_index;
  const double flip_p =
      IsSymmetricClass(instance.class_index) ? model.flip_symmetric : model.flip_other;
  if (rng.Bernoulli(flip_p)) e.flip = SymmetryFlip(instance.class_index, rng);
  const Eigen::Matrix3d noise = rng.SmallRotation(model.rotation_sigma_deg * kDeg * spread *
                                                  RotationDifficulty(instance.class_index));
  e.cam_from_model.rotation = instance.cam_from_model.rotation * e.flip * noise;
  e.cam_from_model.translation =
      instance.cam_from_model.translation +
      TranslationNoise(model.translation_sigma_m * spread, model.depth_factor, rng);
  e.gross = rng.Bernoulli(model.gross_base + model.gross_occlusion * o * o);
  if (e.gross) {
    e.cam_from_model.rotation = rng.Rotation();
    e.cam_from_model.translation += TranslationNoise(0.03, 1.5, rng);
  }
  e.score = std::clamp(0.97 - 0.35 * o - (e.gross ? 0.2 : 0.0) + rng.Normal(0, 0.03), 0.05, 1.0);
  const PixelBox& b = instance.visible_box;
  e.box << b.x1 + rng.Normal(0, 1.5), b.y1 + rng.Normal(0, 1.5), b.x2 + rng.Normal(0, 1.5),
      b.y2 + rng.Normal(0, 1.5);
  return e;
}

PoseCnnFrame SimulatePoseCnn(const FrameView& frame, uint64_t seed) {
  Rng rng(seed);
  const ErrorModel model = PoseCnnModel();
  PoseCnnFrame out;
  for (size_t i = 0; i < frame.instances.size(); ++i) {
    const InstanceView& instance = frame.instances[i];
    const bool found = Detect(instance, model, rng);
    SimEstimate e = PerturbPose(instance, static_cast<int>(i), model, rng);  // drawn either way
    if (found) out.poses.push_back(e);
  }
  const bool false_positive = rng.Bernoulli(0.04);
  if (false_positive && out.poses.size() < kMaxRois && frame.instances.size() < 21) {
    out.poses.push_back(FalsePositive(frame, rng));
  }
  // PoseCNN lists rois by class.
  std::stable_sort(
      out.poses.begin(), out.poses.end(),
      [](const SimEstimate& a, const SimEstimate& b) { return a.class_index < b.class_index; });
  for (const SimEstimate& e : out.poses) {
    Rigid3 icp = e.cam_from_model;
    if (e.gt >= 0) {
      const InstanceView& instance = frame.instances[e.gt];
      const double o = Occlusion(instance);
      const Rigid3& truth = instance.cam_from_model;
      if (e.gross || rng.Bernoulli(0.05 + 0.3 * o * o)) {
        // ICP from a far start: stuck in a local minimum, the surface pulls the translation in.
        icp.translation =
            truth.translation + 0.5 * (e.cam_from_model.translation - truth.translation);
      } else {
        const double spread = 1.0 + 1.5 * o;
        icp.rotation = truth.rotation * e.flip *
                       rng.SmallRotation(2.0 * kDeg * spread * RotationDifficulty(e.class_index));
        icp.translation = truth.translation + TranslationNoise(0.003 * spread, 1.0, rng);
      }
    }
    out.poses_icp.push_back(icp);
    // The real `poses` quaternions have norms 0.008-1.62.
    double norm = std::clamp(std::exp(rng.Normal(0, 0.3)), 0.03, 1.6);
    if (rng.Bernoulli(0.01)) norm = rng.Uniform(0.008, 0.03);
    out.quaternion_norm.push_back(rng.Bernoulli(0.5) ? norm : -norm);
  }
  return out;
}

std::vector<Rigid3> SimulateDenseFusion(const FrameView& frame, const PoseCnnFrame& posecnn,
                                        uint64_t seed) {
  Rng rng(seed);
  const ErrorModel model = DenseFusionModel();
  std::vector<Rigid3> poses;
  for (const SimEstimate& roi : posecnn.poses) {
    if (roi.gt < 0) {
      Rigid3 p = roi.cam_from_model;
      p.translation += TranslationNoise(0.01, 1.0, rng);
      poses.push_back(p);
    } else {
      poses.push_back(PerturbPose(frame.instances[roi.gt], roi.gt, model, rng).cam_from_model);
    }
  }
  return poses;
}

std::vector<SimEstimate> SimulateBopMethod(const FrameView& frame, uint64_t seed, double* time_s) {
  Rng rng(seed);
  const ErrorModel model = BopModel();
  std::vector<SimEstimate> out;
  for (size_t i = 0; i < frame.instances.size(); ++i) {
    const bool found = Detect(frame.instances[i], model, rng);
    SimEstimate e = PerturbPose(frame.instances[i], static_cast<int>(i), model, rng);
    if (found) out.push_back(e);
  }
  if (rng.Bernoulli(0.03) && frame.instances.size() < 21) out.push_back(FalsePositive(frame, rng));
  *time_s = rng.Uniform(0.4, 1.2);
  return out;
}

std::vector<std::vector<Rigid3>> SimulateVideoMethod(const std::vector<FrameView>& window,
                                                     const PoseCnnFrame& keyframe_posecnn,
                                                     uint64_t seed) {
  POSEBENCH_CHECK(!window.empty());
  Rng rng(seed);
  const size_t slots = std::min<size_t>(keyframe_posecnn.poses.size(), kMaxRois);
  std::vector<std::vector<Rigid3>> poses(window.size(), std::vector<Rigid3>(slots));
  for (size_t s = 0; s < slots; ++s) {
    const SimEstimate& roi = keyframe_posecnn.poses[s];
    if (roi.gt < 0) {  // a false detection: tracked as it is
      for (size_t t = 0; t < window.size(); ++t) poses[t][s] = roi.cam_from_model;
      continue;
    }
    const double difficulty = RotationDifficulty(roi.class_index);
    // What tracking cannot average out: a bias for the whole window and symmetric flips.
    const Eigen::Matrix3d flip = rng.Bernoulli(IsSymmetricClass(roi.class_index) ? 0.15 : 0.02)
                                     ? SymmetryFlip(roi.class_index, rng)
                                     : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d bias_rotation = rng.SmallRotation(1.0 * kDeg * difficulty);
    const Eigen::Vector3d bias_translation = TranslationNoise(0.002, 1.5, rng);
    for (size_t t = 0; t < window.size(); ++t) {
      const InstanceView& instance = window[t].instances[roi.gt];
      const double o = Occlusion(instance);
      const double k = static_cast<double>(t + 1);  // frames of context so far
      const double spread = (1.0 + 1.0 * o) / std::sqrt(k);
      Rigid3 p;
      p.rotation = instance.cam_from_model.rotation * flip * bias_rotation *
                   rng.SmallRotation(4.5 * kDeg * spread * difficulty);
      p.translation = instance.cam_from_model.translation + bias_translation +
                      TranslationNoise(0.009 * spread, 1.5, rng);
      if (rng.Bernoulli((0.04 + 0.25 * o * o) * std::exp(-(k - 1) / 2.5))) {
        p.rotation = rng.Rotation();
        p.translation += TranslationNoise(0.03, 1.5, rng);
      }
      poses[t][s] = p;
    }
  }
  return poses;
}

}  // namespace posebench::synth
