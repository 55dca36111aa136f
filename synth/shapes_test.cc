#include "synth/shapes.h"

#include <algorithm>
#include <limits>

#include <gtest/gtest.h>

namespace posebench::synth {
namespace {

TEST(ShapesTest, ExtentsMatchTheRealObjects) {
  for (int c = 1; c <= 21; ++c) {
    const TriangleMesh mesh = MakeYcbvShape(c);
    ASSERT_FALSE(mesh.faces.empty()) << c;
    Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
    for (const Eigen::Vector3d& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3d extent_mm = (hi - lo) * 1000.0;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(extent_mm[k], YcbvExtentMm(c)[k], 1.0) << c << " " << k;
    EXPECT_LT(((hi + lo) / 2).norm(), 1e-9) << "class " << c << " not centred";
  }
}

TEST(ShapesTest, KnownExtents) {
  EXPECT_EQ(YcbvExtentMm(1), Eigen::Vector3d(102, 102, 140));
  EXPECT_EQ(YcbvExtentMm(13), Eigen::Vector3d(160, 160, 55));
  EXPECT_EQ(YcbvExtentMm(21), Eigen::Vector3d(52, 78, 51));
}

TEST(ShapesTest, SamplesLieOnTheSurfaceAndSpanTheExtent) {
  for (int c = 1; c <= 21; ++c) {
    const TriangleMesh mesh = MakeYcbvShape(c);
    const std::vector<Eigen::Vector3d> points = SampleSurface(mesh, 2620, 7);
    ASSERT_EQ(points.size(), 2620u);
    double worst = 0.0;
    for (size_t i = 0; i < points.size(); i += 13) {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3i& f : mesh.faces) {
        best = std::min(best, PointTriangleDistance(points[i], mesh.vertices[f[0]],
                                                    mesh.vertices[f[1]], mesh.vertices[f[2]]));
      }
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 1e-9) << "class " << c;
    Eigen::Vector3d lo = points.front(), hi = lo;
    for (const Eigen::Vector3d& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d extent_mm = (hi - lo) * 1000.0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(extent_mm[k], YcbvExtentMm(c)[k], 6.0) << "class " << c << " axis " << k;
    }
  }
}

TEST(ShapesTest, SamplingIsDeterministicAndSeeded) {
  const TriangleMesh mesh = MakeYcbvShape(14);
  EXPECT_EQ(SampleSurface(mesh, 100, 3), SampleSurface(mesh, 100, 3));
  EXPECT_NE(SampleSurface(mesh, 100, 3), SampleSurface(mesh, 100, 4));
}

TEST(ShapesTest, SamplingIsAreaUniform) {
  // The cracker box is a 72 x 164 x 213 mm cuboid: each face gets points in proportion to its
  // area (binomial counts, checked within 4 standard deviations).
  const TriangleMesh mesh = MakeYcbvShape(2);
  const int n = 40000;
  const std::vector<Eigen::Vector3d> points = SampleSurface(mesh, n, 1);
  const Eigen::Vector3d half = YcbvExtentMm(2) / 2000.0;
  const double areas[3] = {half.y() * half.z(), half.x() * half.z(), half.x() * half.y()};
  const double total = 2 * (areas[0] + areas[1] + areas[2]);
  for (int axis = 0; axis < 3; ++axis) {
    int on_face = 0;
    for (const Eigen::Vector3d& p : points) on_face += std::abs(p[axis] - half[axis]) < 1e-9;
    const double share = areas[axis] / total;
    EXPECT_NEAR(on_face, n * share, 4 * std::sqrt(n * share * (1 - share))) << "axis " << axis;
  }
}

TEST(ShapesTest, PointTriangleDistance) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_DOUBLE_EQ(PointTriangleDistance({0.2, 0.2, 0.5}, a, b, c), 0.5);
  EXPECT_DOUBLE_EQ(PointTriangleDistance({-1, 0, 0}, a, b, c), 1.0);
  EXPECT_NEAR(PointTriangleDistance({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);
}

}  // namespace
}  // namespace posebench::synth
