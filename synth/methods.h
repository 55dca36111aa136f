// Simulated pose estimation methods with known character: each one perturbs the ground truth
// with an error model whose spread grows with occlusion, misses some instances and sometimes
// flips a pose to a symmetric look-alike. The numbers a method scores are never written here;
// they come out of evaluating its files like any real method's.
//
//   PoseCNN-like   rois + `poses` (coarse, unnormalised quaternions) + `poses_icp` (refined
//                  from `poses`: fine when `poses` was close, stuck when it was far)
//   DenseFusion    one pose per PoseCNN roi, independent and more accurate, robust to occlusion
//   BOP method     its own detections, accurate rotations, larger depth error
//   Video method   tracks PoseCNN's keyframe detections through a window of T frames; the noise
//                  averages out over the window (sigma / sqrt(k) after k frames) and gross errors
//                  die out, so its error shrinks with temporal context
//
// Every function is deterministic in its seed.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"
#include "synth/random.h"
#include "synth/scene.h"

namespace posebench::synth {

// How a method's pose differs from the ground truth, as a function of the occlusion
// o = 1 - visible fraction. Sigmas are per axis of a normal distribution.
struct ErrorModel {
  double translation_sigma_m = 0.01;  // x and y in the camera frame
  double depth_factor = 2.0;          // z sigma = depth_factor * translation_sigma_m
  double rotation_sigma_deg = 5.0;    // angle of a rotation about a random axis
  double occlusion_gain = 2.0;        // sigmas scale by (1 + occlusion_gain * o)
  double gross_base = 0.03;           // probability of a gross error: gross_base +
  double gross_occlusion = 0.3;       //   gross_occlusion * o^2 (random rotation, ~5 cm off)
  double flip_symmetric = 0.3;        // probability of a symmetric flip, symmetric classes
  double flip_other = 0.04;           //   and classes with an approximate symmetry
  double miss_base = 0.01;            // probability of a miss: miss_base + miss_occlusion * o^3
  double miss_occlusion = 0.6;
};

// A simulated estimate of one ground-truth instance (gt < 0: a false positive).
struct SimEstimate {
  int gt = -1;
  int class_index = 0;
  Rigid3 cam_from_model;
  double score = 1.0;
  Eigen::Vector4d box = Eigen::Vector4d::Zero();  // x1 y1 x2 y2 pixels
  bool gross = false;
  Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();  // symmetric flip applied (model frame)
};

// The DenseFusion / VideoPose / ADD-S symmetric classes (bowl, wood block, both clamps, foam
// brick) and the classes whose procedural shape has an exact or near symmetry.
bool IsSymmetricClass(int class_index);
// A rotation of the model onto itself (or nearly): 180 deg about the shape's symmetry axis, any
// angle about the axis of a body of revolution. Identity for classes without one.
Eigen::Matrix3d SymmetryFlip(int class_index, Rng& rng);

// Whether the method finds the instance (instances with fewer than 30 visible pixels never).
bool Detect(const InstanceView& instance, const ErrorModel& model, Rng& rng);
// The instance's pose perturbed by `model`, with a score and a box around its visible pixels.
SimEstimate PerturbPose(const InstanceView& instance, int gt, const ErrorModel& model, Rng& rng);

struct PoseCnnFrame {
  std::vector<SimEstimate> poses;       // rois and `poses`, in roi order
  std::vector<Rigid3> poses_icp;        // one per roi
  std::vector<double> quaternion_norm;  // the norm `poses` stores each quaternion with
};
PoseCnnFrame SimulatePoseCnn(const FrameView& frame, uint64_t seed);

// One pose per PoseCNN roi (DenseFusion refines PoseCNN's detections).
std::vector<Rigid3> SimulateDenseFusion(const FrameView& frame, const PoseCnnFrame& posecnn,
                                        uint64_t seed);

// A BOP19 method's estimates and its per-image time in seconds.
std::vector<SimEstimate> SimulateBopMethod(const FrameView& frame, uint64_t seed, double* time_s);

// The video method on a window of frames (oldest first, the keyframe last). Slots are the
// keyframe's PoseCNN rois; result[t][slot] is the pose in window frame t.
std::vector<std::vector<Rigid3>> SimulateVideoMethod(const std::vector<FrameView>& window,
                                                     const PoseCnnFrame& keyframe_posecnn,
                                                     uint64_t seed);

}  // namespace posebench::synth
