#include "synth/methods.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

namespace posebench::synth {
namespace {

InstanceView Instance(int class_index, double visible_fraction, double x) {
  InstanceView inst;
  inst.class_index = class_index;
  inst.cam_from_model.translation = Eigen::Vector3d(x, 0.0, 0.8);
  inst.visible_fraction = visible_fraction;
  inst.alone_pixels = 5000;
  inst.visible_pixels = static_cast<int64_t>(5000 * visible_fraction);
  inst.visible_box = PixelBox{100, 100, 200, 200, inst.visible_pixels};
  return inst;
}

FrameView Frame(double visible_fraction) {
  FrameView frame;
  frame.id = FrameId{48, 1};
  for (int c : {1, 3, 7, 14, 16, 21})
    frame.instances.push_back(Instance(c, visible_fraction, 0.02 * c));
  return frame;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double TranslationError(const Rigid3& a, const Rigid3& b) {
  return (a.translation - b.translation).norm();
}

TEST(MethodsTest, PoseCnnRoisAndQuaternionNorms) {
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const FrameView frame = Frame(0.9);
    const PoseCnnFrame out = SimulatePoseCnn(frame, seed);
    ASSERT_EQ(out.poses_icp.size(), out.poses.size());
    ASSERT_EQ(out.quaternion_norm.size(), out.poses.size());
    EXPECT_LE(out.poses.size(), frame.instances.size() + 1);
    std::set<int> classes;
    for (size_t r = 0; r < out.poses.size(); ++r) {
      EXPECT_TRUE(classes.insert(out.poses[r].class_index).second) << "two rois of one class";
      if (r > 0) {
        EXPECT_LE(out.poses[r - 1].class_index, out.poses[r].class_index);
      }
      EXPECT_GE(std::abs(out.quaternion_norm[r]), 0.008);
      EXPECT_LE(std::abs(out.quaternion_norm[r]), 1.62);
    }
  }
}

TEST(MethodsTest, ErrorsAndMissesGrowWithOcclusion) {
  std::vector<double> clear_errors, occluded_errors;
  int clear_found = 0, occluded_found = 0;
  const ErrorModel model;
  Rng rng(5);
  for (int i = 0; i < 4000; ++i) {
    const InstanceView clear = Instance(3, 1.0, 0.0), occluded = Instance(3, 0.25, 0.0);
    clear_found += Detect(clear, model, rng);
    occluded_found += Detect(occluded, model, rng);
    clear_errors.push_back(
        TranslationError(PerturbPose(clear, 0, model, rng).cam_from_model, clear.cam_from_model));
    occluded_errors.push_back(TranslationError(PerturbPose(occluded, 0, model, rng).cam_from_model,
                                               occluded.cam_from_model));
  }
  EXPECT_GT(clear_found, occluded_found);
  EXPECT_GT(Median(occluded_errors), 1.5 * Median(clear_errors));
  // Too few visible pixels: never found.
  InstanceView hidden = Instance(3, 0.001, 0.0);
  EXPECT_FALSE(Detect(hidden, ErrorModel{.miss_base = 0.0, .miss_occlusion = 0.0}, rng));
}

TEST(MethodsTest, IcpAndDenseFusionBeatPoseCnnVideoImprovesWithContext) {
  std::vector<double> posecnn, icp, densefusion, video_first, video_last;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const FrameView frame = Frame(0.8);
    const PoseCnnFrame out = SimulatePoseCnn(frame, seed);
    const std::vector<Rigid3> df = SimulateDenseFusion(frame, out, seed + 1000);
    const std::vector<FrameView> window(10, frame);
    const std::vector<std::vector<Rigid3>> video = SimulateVideoMethod(window, out, seed + 2000);
    ASSERT_EQ(video.size(), 10u);
    for (size_t r = 0; r < out.poses.size(); ++r) {
      if (out.poses[r].gt < 0) continue;
      const Rigid3& truth = frame.instances[out.poses[r].gt].cam_from_model;
      posecnn.push_back(TranslationError(out.poses[r].cam_from_model, truth));
      icp.push_back(TranslationError(out.poses_icp[r], truth));
      densefusion.push_back(TranslationError(df[r], truth));
      video_first.push_back(TranslationError(video.front()[r], truth));
      video_last.push_back(TranslationError(video.back()[r], truth));
    }
  }
  EXPECT_LT(Median(icp), 0.6 * Median(posecnn));
  EXPECT_LT(Median(densefusion), 0.8 * Median(posecnn));
  EXPECT_LT(Median(video_last), 0.6 * Median(video_first));
  EXPECT_LT(Median(video_last), Median(densefusion));
}

TEST(MethodsTest, SymmetryFlipMapsTheShapeOntoItself) {
  Rng rng(1);
  for (int c : {2, 13, 16, 21}) {
    const Eigen::Matrix3d flip = SymmetryFlip(c, rng);
    EXPECT_NEAR((flip * flip.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_GT(RotationErrorDeg(flip, Eigen::Matrix3d::Identity()), 0.0) << c;
  }
  EXPECT_TRUE(SymmetryFlip(15, rng).isIdentity());  // the power drill has no symmetry
}

TEST(MethodsTest, Deterministic) {
  const FrameView frame = Frame(0.7);
  const PoseCnnFrame a = SimulatePoseCnn(frame, 9), b = SimulatePoseCnn(frame, 9);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t r = 0; r < a.poses.size(); ++r) {
    EXPECT_EQ(a.poses[r].cam_from_model.rotation, b.poses[r].cam_from_model.rotation);
    EXPECT_EQ(a.poses_icp[r].translation, b.poses_icp[r].translation);
  }
}

}  // namespace
}  // namespace posebench::synth
