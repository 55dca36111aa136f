#include "metrics/depth_render.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/object_classes.h"
#include "loaders/models/mesh.h"
#include "tests/support/test_data.h"

namespace posebench {
namespace {

constexpr int kW = 640, kH = 480;

// A torus (hides parts of itself from most views), radii in metres.
TriangleMesh Torus(double big, double small, int n_around, int n_tube) {
  TriangleMesh m;
  for (int i = 0; i < n_around; ++i) {
    const double a = 2 * M_PI * i / n_around;
    for (int j = 0; j < n_tube; ++j) {
      const double b = 2 * M_PI * j / n_tube;
      const double r = big + small * std::cos(b);
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), small * std::sin(b));
    }
  }
  for (int i = 0; i < n_around; ++i) {
    for (int j = 0; j < n_tube; ++j) {
      const int v00 = i * n_tube + j, v01 = i * n_tube + (j + 1) % n_tube;
      const int v10 = ((i + 1) % n_around) * n_tube + j;
      const int v11 = ((i + 1) % n_around) * n_tube + (j + 1) % n_tube;
      m.faces.emplace_back(v00, v10, v11);
      m.faces.emplace_back(v00, v11, v01);
    }
  }
  return m;
}

// Brute-force reference at the pixel centre (x + 0.5, y + 0.5): the ray through it against every
// triangle whose pixel bounds (one pixel wider) hold the pixel, Moller-Trumbore in the camera
// frame. A triangle contains the centre when every barycentric weight is > kMargin, misses it
// when one is < -kMargin; anything between is ambiguous (centre on an edge, up to rounding).
struct Reference {
  std::vector<double> depth;  // nearest containing triangle's z, 0 when none
  std::vector<int> inside;    // triangles containing the centre
  std::vector<char> ambiguous;
};

Reference RayCast(const TriangleMesh& mesh, const Rigid3& pose, const Intrinsics& k) {
  constexpr double kMargin = 1e-6;
  Reference ref{std::vector<double>(kW * kH, 0.0), std::vector<int>(kW * kH, 0),
                std::vector<char>(kW * kH, 0)};
  std::vector<Eigen::Vector3d> cam;
  for (const Eigen::Vector3d& v : mesh.vertices) cam.push_back(pose * v);
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d &a = cam[f[0]], &b = cam[f[1]], &c = cam[f[2]];
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    for (const Eigen::Vector3d* p : {&a, &b, &c}) {
      const Eigen::Vector2d q = k.Project(*p);
      u_lo = std::min(u_lo, q.x());
      u_hi = std::max(u_hi, q.x());
      v_lo = std::min(v_lo, q.y());
      v_hi = std::max(v_hi, q.y());
    }
    const int x1 = std::max(0, static_cast<int>(std::floor(u_lo)) - 2);
    const int x2 = std::min(kW - 1, static_cast<int>(std::ceil(u_hi)) + 1);
    const int y1 = std::max(0, static_cast<int>(std::floor(v_lo)) - 2);
    const int y2 = std::min(kH - 1, static_cast<int>(std::ceil(v_hi)) + 1);
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    for (int y = y1; y <= y2; ++y) {
      for (int x = x1; x <= x2; ++x) {
        const Eigen::Vector3d d((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d pv = d.cross(e2);
        const double det = e1.dot(pv);
        if (std::abs(det) < 1e-300) continue;
        const Eigen::Vector3d tv = -a;  // ray origin (0) minus a
        const double u = tv.dot(pv) / det;
        const Eigen::Vector3d qv = tv.cross(e1);
        const double v = d.dot(qv) / det;
        const double t = e2.dot(qv) / det;  // = z, d.z() == 1
        const double w = 1.0 - u - v;
        const size_t i = static_cast<size_t>(y) * kW + x;
        if (u > kMargin && v > kMargin && w > kMargin) {
          ++ref.inside[i];
          if (ref.depth[i] == 0.0 || t < ref.depth[i]) ref.depth[i] = t;
        } else if (u >= -kMargin && v >= -kMargin && w >= -kMargin) {
          ref.ambiguous[i] = 1;
        }
      }
    }
  }
  return ref;
}

Rigid3 RandomPose(std::mt19937& rng, double z) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Rigid3 pose;
  pose.rotation = q.toRotationMatrix();
  pose.translation = Eigen::Vector3d(0.05 * g(rng), 0.05 * g(rng), z);
  return pose;
}

// Compares every pixel whose centre is unambiguous; counts the pixels compared whose centre is
// inside exactly one triangle, and inside several (a closed surface: front and back).
void ExpectEqualsRayCast(const TriangleMesh& mesh, const Rigid3& pose, const Intrinsics& k,
                         const std::string& what, int* single, int* several) {
  DepthRenderer renderer(kW, kH);
  const PixelRect bounds = renderer.Render(mesh.vertices, mesh.faces, pose, k);
  const Reference ref = RayCast(mesh, pose, k);
  int mismatches = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const size_t i = static_cast<size_t>(y) * kW + x;
      const float got = renderer.depth()[i];
      if (got != 0.0f) {
        EXPECT_TRUE(x >= bounds.x1 && x <= bounds.x2 && y >= bounds.y1 && y <= bounds.y2);
      }
      if (ref.ambiguous[i]) continue;
      if (ref.inside[i] == 1) ++*single;
      if (ref.inside[i] > 1) ++*several;
      // float rounding of the same z (the double formulas differ by ~1e-15 relative)
      const double tol = ref.depth[i] * 1.2e-7;
      if (std::abs(got - ref.depth[i]) > tol && ++mismatches <= 5) {
        ADD_FAILURE() << what << " pixel (" << x << ", " << y << "): rendered " << got
                      << ", ray cast " << ref.depth[i] << " (" << ref.inside[i]
                      << " triangles contain the centre)";
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << what;
}

TEST(DepthRenderer, EqualsRayTriangleReferenceOnATorus) {
  const TriangleMesh torus = Torus(0.05, 0.02, 48, 24);
  std::mt19937 rng(3);
  int single = 0, several = 0;
  for (int trial = 0; trial < 6; ++trial) {
    ExpectEqualsRayCast(torus, RandomPose(rng, 0.35 + 0.15 * trial), kYcbvCamera1,
                        "torus trial " + std::to_string(trial), &single, &several);
  }
  EXPECT_EQ(single, 0);        // closed: every ray that enters leaves
  EXPECT_GT(several, 150000);  // front and back of the tube, up to four layers
}

// Random triangles that overlap and cut through each other: single layers, and the depth test
// between unrelated triangles.
TEST(DepthRenderer, EqualsRayTriangleReferenceOnATriangleSoup) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  TriangleMesh soup;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k)
      soup.vertices.push_back(c + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    soup.faces.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  int single = 0, several = 0;
  for (int trial = 0; trial < 3; ++trial) {
    ExpectEqualsRayCast(soup, RandomPose(rng, 0.6 + 0.2 * trial), kYcbvCamera1,
                        "soup trial " + std::to_string(trial), &single, &several);
  }
  EXPECT_GT(single, 20000);
  EXPECT_GT(several, 50000);
}

TEST(DepthRenderer, EqualsRayTriangleReferenceOnRealModels) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937 rng(5);
  int single = 0, several = 0;
  for (int c : {1, 2, 10, 19}) {
    const std::string name(kYcbvClassNames[static_cast<size_t>(c - 1)]);
    const TriangleMesh mesh = LoadMesh(*dir + "/models/" + name + "/textured.obj");
    ExpectEqualsRayCast(mesh, RandomPose(rng, 0.8), kYcbvCamera2, name, &single, &several);
  }
  EXPECT_GT(several, 80000);
}

TEST(DepthRenderer, ClosedSurfaceOrientation) {
  TriangleMesh torus = Torus(0.05, 0.02, 24, 12);
  const int o = ClosedSurfaceOrientation(torus.vertices, torus.faces);
  EXPECT_NE(o, 0);
  TriangleMesh flipped = torus;
  for (Eigen::Vector3i& f : flipped.faces) std::swap(f[1], f[2]);
  EXPECT_EQ(ClosedSurfaceOrientation(flipped.vertices, flipped.faces), -o);
  TriangleMesh open = torus;
  open.faces.pop_back();
  EXPECT_EQ(ClosedSurfaceOrientation(open.vertices, open.faces), 0);
  TriangleMesh mixed = torus;
  std::swap(mixed.faces[5][1], mixed.faces[5][2]);  // one face against its neighbours
  EXPECT_EQ(ClosedSurfaceOrientation(mixed.vertices, mixed.faces), 0);
  TriangleMesh doubled = torus;
  doubled.faces.push_back(torus.faces[0]);
  EXPECT_EQ(ClosedSurfaceOrientation(doubled.vertices, doubled.faces), 0);
  TriangleMesh repeated = torus;
  repeated.faces[0][1] = repeated.faces[0][0];
  EXPECT_EQ(ClosedSurfaceOrientation(repeated.vertices, repeated.faces), 0);
  EXPECT_EQ(ClosedSurfaceOrientation(torus.vertices, {}), 0);
  // Two closed parts oriented both ways (a small torus turned over, appended apart from the big
  // one: the total volume is still positive, but the small part's front faces would be
  // skipped), as synth's power drill had its chuck.
  TriangleMesh two = torus;
  const TriangleMesh small = Torus(0.02, 0.008, 24, 12);
  const int offset = static_cast<int>(two.vertices.size());
  for (const Eigen::Vector3d& v : small.vertices)
    two.vertices.push_back(v + Eigen::Vector3d(0.2, 0, 0));
  for (const Eigen::Vector3i& f : small.faces)
    two.faces.emplace_back(f[0] + offset, f[2] + offset, f[1] + offset);
  EXPECT_EQ(ClosedSurfaceOrientation(two.vertices, two.faces), 0);
  // The same parts oriented alike are closed.
  for (size_t i = torus.faces.size(); i < two.faces.size(); ++i)
    std::swap(two.faces[i][1], two.faces[i][2]);
  EXPECT_EQ(ClosedSurfaceOrientation(two.vertices, two.faces),
            ClosedSurfaceOrientation(torus.vertices, torus.faces));
}

// Skipping back faces of a closed surface leaves the image as it was, bit for bit; the opposite
// orientation (skipping the front faces) changes it, so the skipping happens.
void ExpectCullingKeepsTheImage(const TriangleMesh& mesh, const Rigid3& pose, const Intrinsics& k,
                                const std::string& what) {
  const int o = ClosedSurfaceOrientation(mesh.vertices, mesh.faces);
  ASSERT_NE(o, 0) << what;
  DepthRenderer all(kW, kH), culled(kW, kH), wrong(kW, kH);
  const PixelRect b_all = all.Render(mesh.vertices, mesh.faces, pose, k, 1000.0);
  const PixelRect b_culled = culled.Render(mesh.vertices, mesh.faces, pose, k, 1000.0, o);
  wrong.Render(mesh.vertices, mesh.faces, pose, k, 1000.0, -o);
  int differ = 0;
  for (size_t i = 0; i < all.depth().size(); ++i) differ += all.depth()[i] != culled.depth()[i];
  EXPECT_EQ(differ, 0) << what;
  EXPECT_TRUE(b_all.x1 == b_culled.x1 && b_all.x2 == b_culled.x2 && b_all.y1 == b_culled.y1 &&
              b_all.y2 == b_culled.y2)
      << what;
  EXPECT_NE(all.depth(), wrong.depth()) << what;
}

TEST(DepthRenderer, SkippingBackFacesOfAClosedSurfaceKeepsTheImage) {
  const TriangleMesh torus = Torus(0.05, 0.02, 48, 24);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 8; ++trial) {
    ExpectCullingKeepsTheImage(torus, RandomPose(rng, 0.3 + 0.1 * trial), kYcbvCamera1,
                               "torus trial " + std::to_string(trial));
  }
  // Part of the torus behind the camera: its triangles there are skipped, the surface drawn is
  // open, and nothing is culled (the same image as without, even told the wrong orientation).
  Rigid3 straddle = RandomPose(rng, 0.0);
  straddle.translation.z() = 0.01;
  const int o = ClosedSurfaceOrientation(torus.vertices, torus.faces);
  DepthRenderer all(kW, kH), culled(kW, kH);
  all.Render(torus.vertices, torus.faces, straddle, kYcbvCamera1, 1000.0);
  culled.Render(torus.vertices, torus.faces, straddle, kYcbvCamera1, 1000.0, -o);
  EXPECT_EQ(all.depth(), culled.depth());
}

TEST(DepthRenderer, SkippingBackFacesUnderMatricesThatAreNoRotation) {
  // BOP CSV rows are used as written (eval/bop19.h): a reflection turns the surface's orientation
  // over, a scale or shear with a positive determinant keeps it; the images equal those drawn
  // without skipping (a reflected pose skipped by the mesh's own orientation lost its front).
  const TriangleMesh torus = Torus(0.05, 0.02, 48, 24);
  const int o = ClosedSurfaceOrientation(torus.vertices, torus.faces);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    Rigid3 pose = RandomPose(rng, 0.4 + 0.1 * trial);
    Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
    shear(0, 1) = 0.3;
    for (const Eigen::Matrix3d& m :
         {Eigen::Matrix3d(pose.rotation * Eigen::Vector3d(1, 1, -1).asDiagonal()),
          Eigen::Matrix3d(-pose.rotation), Eigen::Matrix3d(1.002 * pose.rotation),
          Eigen::Matrix3d(pose.rotation * shear)}) {
      const Rigid3 raw{m, pose.translation};
      DepthRenderer all(kW, kH), culled(kW, kH);
      all.Render(torus.vertices, torus.faces, raw, kYcbvCamera1, 1000.0);
      culled.Render(torus.vertices, torus.faces, raw, kYcbvCamera1, 1000.0, o);
      EXPECT_EQ(all.depth(), culled.depth()) << "trial " << trial << " det " << m.determinant();
    }
  }
}

TEST(DepthRenderer, SkippingBackFacesOfRealClosedModelsKeepsTheImage) {
  const auto dir = testing_support::RealYcbvDir();
  if (!dir) GTEST_SKIP() << "real data absent: set POSEBENCH_DATA (default ../shared/data)";
  std::mt19937 rng(9);
  int closed = 0;
  for (int c = 1; c <= 21; ++c) {
    const std::string name(kYcbvClassNames[static_cast<size_t>(c - 1)]);
    MeshLoadOptions options;
    options.join_identical_vertices = false;
    const TriangleMesh mesh = LoadMesh(*dir + "/models/" + name + "/textured.obj", options);
    if (ClosedSurfaceOrientation(mesh.vertices, mesh.faces) == 0) continue;
    ++closed;
    for (int trial = 0; trial < 2; ++trial) {
      ExpectCullingKeepsTheImage(mesh, RandomPose(rng, 0.5 + 0.3 * trial), kYcbvCamera2,
                                 name + " trial " + std::to_string(trial));
    }
  }
  EXPECT_GE(closed, 1);
  std::cout << closed << " of the 21 ycbv meshes are closed surfaces\n";
}

// bop_toolkit's convention: pixel (x, y) samples the image point (x + 0.5, y + 0.5), not (x, y).
TEST(DepthRenderer, PixelCentresAreHalfIntegerImagePoints) {
  // A fronto-parallel square at z = 2 covering the image points u in [100.2, 110.7] and
  // v in [50.6, 60.4].
  const Intrinsics k{1000, 1000, 320, 240};
  const double z = 2.0;
  auto back = [&](double u, double v) {
    return Eigen::Vector3d((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
  };
  TriangleMesh square;
  square.vertices = {back(100.2, 50.6), back(110.7, 50.6), back(110.7, 60.4), back(100.2, 60.4)};
  square.faces = {{0, 1, 2}, {0, 2, 3}};
  DepthRenderer renderer(kW, kH);
  const PixelRect b = renderer.Render(square.vertices, square.faces, Rigid3::Identity(), k, 1000);
  // x + 0.5 in [100.2, 110.7]: x = 100 ... 110; y + 0.5 in [50.6, 60.4]: y = 51 ... 59.
  EXPECT_EQ(b.x1, 100);
  EXPECT_EQ(b.x2, 110);
  EXPECT_EQ(b.y1, 51);
  EXPECT_EQ(b.y2, 59);
  int covered = 0;
  for (float d : renderer.depth()) {
    if (d != 0.0f) {
      ++covered;
      EXPECT_EQ(d, 2000.0f);  // depth_scale 1000: millimetres
    }
  }
  EXPECT_EQ(covered, 11 * 9);
  // A second render replaces the first.
  Rigid3 moved;
  moved.translation = Eigen::Vector3d(2.0, 0, 0);  // out of the image
  EXPECT_TRUE(renderer.Render(square.vertices, square.faces, moved, k).empty());
  EXPECT_EQ(std::count(renderer.depth().begin(), renderer.depth().end(), 0.0f), kW * kH);
}

TEST(DepthRenderer, SkipsTrianglesReachingBehindTheCamera) {
  TriangleMesh tri;
  tri.vertices = {{-0.1, -0.1, 1.0}, {0.1, -0.1, 1.0}, {0.0, 0.1, -0.5}};
  tri.faces = {{0, 1, 2}};
  DepthRenderer renderer(kW, kH);
  EXPECT_TRUE(renderer.Render(tri.vertices, tri.faces, Rigid3::Identity(), kYcbvCamera1).empty());
}

}  // namespace
}  // namespace posebench
