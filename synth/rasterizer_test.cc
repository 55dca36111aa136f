#include "synth/rasterizer.h"

#include <cmath>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "synth/scene.h"
#include "synth/shapes.h"

namespace posebench::synth {
namespace {

std::vector<TriangleMesh> Shapes() {
  std::vector<TriangleMesh> shapes;
  for (int c = 1; c <= 21; ++c) shapes.push_back(MakeYcbvShape(c));
  return shapes;
}

TEST(RasterizerTest, FrontoParallelBoxDepthAndArea) {
  // A 0.1 m square face at z = 1 m covers about (0.1 * f)^2 pixels at depth 1 minus half the
  // box depth.
  TriangleMesh box = MakeYcbvShape(21);  // 52 x 78 x 51 mm
  Rasterizer r(kYcbvCamera1, kImageWidth, kImageHeight);
  Rigid3 pose;
  pose.translation = Eigen::Vector3d(0, 0, 1.0);
  r.Draw(box, pose, 1);
  const PixelBox cover = r.Coverage(box, pose);
  const double expected = 0.052 * 1066.778 / 0.9745 * 0.078 * 1067.487 / 0.9745;
  EXPECT_NEAR(static_cast<double>(cover.count), expected, expected * 0.05);
  const size_t centre = 241 * kImageWidth + 313;
  EXPECT_NEAR(r.depth()[centre], 1.0 - 0.0255, 1e-6);
  EXPECT_EQ(r.ids()[centre], 1);
  EXPECT_EQ(r.IdBoxes(1)[1].count, cover.count);
}

TEST(RasterizerTest, NearerObjectOccludes) {
  TriangleMesh box = MakeYcbvShape(21);
  Rasterizer r(kYcbvCamera1, kImageWidth, kImageHeight);
  Rigid3 far, near;
  far.translation = Eigen::Vector3d(0, 0, 1.0);
  near.translation = Eigen::Vector3d(0.02, 0, 0.8);
  r.Draw(box, near, 2);
  r.Draw(box, far, 1);
  const std::vector<PixelBox> boxes = r.IdBoxes(2);
  EXPECT_GT(boxes[1].count, 0);
  EXPECT_LT(boxes[1].count, r.Coverage(box, far).count);
  EXPECT_EQ(boxes[2].count, r.Coverage(box, near).count);
}

// The depth rendered at a model point's pixel is that point's camera z, for visible points.
TEST(RasterizerTest, DepthAtModelPointsOfARenderedScene) {
  const std::vector<TriangleMesh> shapes = Shapes();
  SceneLayoutOptions options;
  options.frames = 3;
  const Scene scene = MakeScene(options, 11, 48, {2, 5, 13, 14, 17, 19, 21}, shapes);
  Rasterizer r(kYcbvCamera1, kImageWidth, kImageHeight);
  const FrameView view = RenderFrame(scene, 2, shapes, kYcbvCamera1, true, r);
  int checked = 0, close = 0;
  for (size_t i = 0; i < view.instances.size(); ++i) {
    const InstanceView& inst = view.instances[i];
    EXPECT_GT(inst.visible_fraction, 0.0);
    EXPECT_LE(inst.visible_fraction, 1.0);
    for (const Eigen::Vector3d& x : SampleSurface(shapes[inst.class_index - 1], 500, 5)) {
      const Eigen::Vector3d x_in_cam = inst.cam_from_model * x;
      const Eigen::Vector2d p = kYcbvCamera1.Project(x_in_cam);
      // Boxes contain every projected point.
      EXPECT_GE(p.x(), inst.projected_box[0] - 1e-9);
      EXPECT_LE(p.x(), inst.projected_box[2] + 1e-9);
      EXPECT_GE(p.y(), inst.projected_box[1] - 1e-9);
      EXPECT_LE(p.y(), inst.projected_box[3] + 1e-9);
      const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
      if (u < 1 || u >= kImageWidth - 1 || v < 1 || v >= kImageHeight - 1) continue;  // truncated
      const auto at = [&](int du, int dv) {
        return static_cast<size_t>(v + dv) * kImageWidth + u + du;
      };
      if (r.ids()[at(0, 0)] != i + 1) continue;  // occluded by another object
      // A visible pixel of the instance: it lies in the visible box.
      EXPECT_GE(u, inst.visible_box.x1);
      EXPECT_LE(u, inst.visible_box.x2);
      EXPECT_GE(v, inst.visible_box.y1);
      EXPECT_LE(v, inst.visible_box.y2);
      // Away from silhouettes the rendered depth at the pixel centre differs from the point's z
      // by at most the depth change across the (up to 0.71 pixel) offset to the centre.
      double slope = 0.0;
      bool interior = true;
      for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        interior = interior && r.ids()[at(du, dv)] == i + 1;
        slope = std::max(
            slope, static_cast<double>(std::abs(r.depth()[at(du, dv)] - r.depth()[at(0, 0)])));
      }
      // Skip silhouettes: against another object, and inside the object (a rim in front of the
      // inner wall, where the pixel centre can miss a feature thinner than a pixel).
      if (!interior || slope > 0.01) continue;
      const double tolerance = 0.75 * slope + 0.001;
      const double rendered = r.depth()[at(0, 0)];
      if (rendered < x_in_cam.z() - tolerance) continue;  // a nearer face of the same object
      ++checked;
      EXPECT_LE(rendered, x_in_cam.z() + tolerance)
          << "class " << inst.class_index << ": rendered behind a visible point";
      close += std::abs(rendered - x_in_cam.z()) <= tolerance ? 1 : 0;
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_EQ(close, checked);
}

TEST(SceneTest, DealtClassesAreDistinctAndCoverEveryClass) {
  SceneLayoutOptions options;
  const std::vector<std::vector<int>> scenes = DealSceneClasses(options, 1, 12);
  ASSERT_EQ(scenes.size(), 12u);
  std::set<int> all;
  for (const std::vector<int>& classes : scenes) {
    EXPECT_GE(classes.size(), 3u);
    EXPECT_LE(classes.size(), 9u);
    EXPECT_EQ(std::set<int>(classes.begin(), classes.end()).size(), classes.size());
    all.insert(classes.begin(), classes.end());
  }
  EXPECT_EQ(all.size(), 21u);
  EXPECT_EQ(*all.begin(), 1);
  EXPECT_EQ(*all.rbegin(), 21);
  EXPECT_EQ(DealSceneClasses(options, 1, 12), scenes);
  EXPECT_NE(DealSceneClasses(options, 2, 12), scenes);
}

TEST(SceneTest, ObjectsRestOnTheTableAndTheCameraMovesSmoothly) {
  std::vector<TriangleMesh> shapes = Shapes();
  SceneLayoutOptions options;
  options.frames = 30;
  const Scene scene = MakeScene(options, 3, 50, {1, 3, 10, 13, 16}, shapes);
  ASSERT_EQ(scene.objects.size(), 5u);
  for (const SceneObject& o : scene.objects) {
    double min_z = 1e9;
    for (const Eigen::Vector3d& v : shapes[o.class_index - 1].vertices) {
      min_z = std::min(min_z, (o.world_from_model * v).z());
    }
    EXPECT_NEAR(min_z, 0.0, 1e-12) << o.class_index;
  }
  ASSERT_EQ(scene.cam_from_world.size(), 30u);
  for (size_t f = 1; f < scene.cam_from_world.size(); ++f) {
    const Rigid3 step = scene.cam_from_world[f] * scene.cam_from_world[f - 1].Inverse();
    EXPECT_LT(step.translation.norm(), 0.03) << f;
    EXPECT_LT(RotationErrorDeg(step.rotation, Eigen::Matrix3d::Identity()), 2.0) << f;
  }
}

// `synth --scenes 2 --frames 300` aborted on "no synthetic scene layout fits the view": a long
// video's orbit went all the way round. Now the orbit of a long video sweeps no further than a
// 120-frame one, and every layout of the first scenes fits (seed 1 failed at 240 frames before).
TEST(SceneTest, LongVideosFitTheView) {
  const std::vector<TriangleMesh> shapes = Shapes();
  SceneLayoutOptions options;
  options.frames = 300;
  const std::vector<std::vector<int>> classes = DealSceneClasses(options, 1, 2);
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(MakeScene(options, 1, 48 + s, classes[s], shapes).cam_from_world.size(), 300u);
  }
}

}  // namespace
}  // namespace posebench::synth
