// The two versions of DepthRenderer's face loop (metrics/depth_render_kernels.h) give the same
// image and bounds bit for bit, on random triangles of every size, on the image's edges (the
// AVX2 version's last four samples of a row cross the row's end there), with back faces skipped,
// with vertices behind the camera, degenerate and non-finite ones.
#include "metrics/depth_render_kernels.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace posebench::depth_render_kernels {
namespace {

// As DepthRenderer::Draw projects a vertex: u, v (minus half a pixel), 1/z, the clamped ceil
// and floor.
ProjectedVertex Project(double u, double v, double z, int width, int height) {
  if (!(z > 0)) return {0.0, 0.0, 0.0, 0, 0, 0, 0};
  const auto clamp = [](double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; };
  return {u,
          v,
          1.0 / z,
          static_cast<int>(clamp(std::ceil(u), -1.0, width)),
          static_cast<int>(clamp(std::floor(u), -1.0, width)),
          static_cast<int>(clamp(std::ceil(v), -1.0, height)),
          static_cast<int>(clamp(std::floor(v), -1.0, height))};
}

struct Soup {
  std::vector<ProjectedVertex> verts;
  std::vector<int> faces;
};

// Triangles of a size drawn from a wide range (a fraction of a pixel to most of the image, or to
// max_size pixels), placed anywhere including across the image's borders, some sharing vertices.
Soup RandomSoup(uint32_t seed, int width, int height, int n_faces, double max_size = 200.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Soup s;
  for (int f = 0; f < n_faces; ++f) {
    const double size = std::pow(10.0, -0.5 + (std::log10(max_size) + 0.5) * unit(rng));
    const double cu = -20 + (width + 40) * unit(rng), cv = -20 + (height + 40) * unit(rng);
    for (int k = 0; k < 3; ++k) {
      if (k > 0 && f > 0 && unit(rng) < 0.2) {  // a vertex shared with an earlier face
        s.faces.push_back(s.faces[static_cast<size_t>(rng() % s.faces.size())]);
        continue;
      }
      const double z = 0.3 + 2 * unit(rng);
      s.verts.push_back(Project(cu + size * (unit(rng) - 0.5), cv + size * (unit(rng) - 0.5),
                                unit(rng) < 0.01 ? -z : z, width, height));
      s.faces.push_back(static_cast<int>(s.verts.size()) - 1);
    }
  }
  return s;
}

void ExpectSameImages(const Soup& s, int width, int height, double back_sign,
                      const std::vector<float>& before = {}) {
  std::vector<float> a =
      before.empty() ? std::vector<float>(static_cast<size_t>(width) * height) : before;
  std::vector<float> b = a;
  int box_a[4] = {0, 0, -1, -1}, box_b[4] = {0, 0, -1, -1};
  const int n = static_cast<int>(s.verts.size());
  const size_t nf = s.faces.size() / 3;
  EXPECT_EQ(DrawFacesPortable(s.verts.data(), n, s.faces.data(), nf, back_sign, 1000.0, a.data(),
                              width, height, box_a, false),
            -1);
  EXPECT_EQ(DrawFacesAvx2(s.verts.data(), n, s.faces.data(), nf, back_sign, 1000.0, b.data(), width,
                          height, box_b, before.empty()),
            -1);
  size_t differ = 0, drawn = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    differ += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
    drawn += a[i] != 0.0f && (before.empty() || std::memcmp(&a[i], &before[i], 4) != 0);
  }
  EXPECT_EQ(differ, 0u) << width << "x" << height << " back_sign " << back_sign;
  EXPECT_GT(drawn, 0u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(box_a[k], box_b[k]) << k;
}

TEST(DepthRenderKernels, VersionsAgreeBitForBitOnRandomTriangles) {
  if (!HasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: one version only";
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{37, 29}, std::pair{5, 3}}) {
    for (uint32_t seed = 1; seed <= 4; ++seed) {
      const Soup s = RandomSoup(seed, w, h, 3000);
      for (const double back_sign : {0.0, 1.0, -1.0}) ExpectSameImages(s, w, h, back_sign);
    }
  }
  // Small triangles only, face counts that are not multiples of four: the last one to three
  // faces are taken one by one after the four-at-a-time loop.
  for (uint32_t seed = 1; seed <= 150; ++seed) {
    const Soup s = RandomSoup(100 + seed, 64, 48, 100 + static_cast<int>(seed % 3) + 1, 8.0);
    ExpectSameImages(s, 64, 48, 0.0);
  }
}

TEST(DepthRenderKernels, VersionsAgreeOnDegenerateAndNonFiniteVertices) {
  if (!HasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: one version only";
  const int w = 64, h = 48;
  Soup s = RandomSoup(7, w, h, 400);
  const double huge = 1e300, inf = std::numeric_limits<double>::infinity();
  // A sliver, a triangle with a vertex far outside (weights overflow), one with an infinite
  // coordinate, one with a repeated vertex.
  for (const double u : {30.0, 30.000001, huge, -huge, inf}) {
    s.verts.push_back(Project(10, 10, 1.0, w, h));
    s.verts.push_back(Project(50, 40, 1.5, w, h));
    s.verts.push_back(Project(u, 20, 0.8, w, h));
    for (int k = 3; k >= 1; --k) s.faces.push_back(static_cast<int>(s.verts.size()) - k);
  }
  s.faces.insert(s.faces.end(), {0, 0, 1});
  ExpectSameImages(s, w, h, 0.0);
}

TEST(DepthRenderKernels, VersionsAgreeOnStackedTriangles) {
  // Triangles of one size starting at the same sample, at different depths and in random order
  // (a mesh's adjacent faces do this): the AVX2 version's groups must not test one pixel in two
  // lanes of one vector, and a group drawn before it is full must keep its lanes apart.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int w = 24, h = 16;
  Soup s;
  for (int f = 0; f < 400; ++f) {
    const double x0 = 3 + 4 * static_cast<int>(rng() % 4), y0 = 2 + 3 * static_cast<int>(rng() % 3);
    const double size = 1.2 + 2.5 * static_cast<int>(rng() % 3);
    const double z = 0.5 + unit(rng);
    const bool flip = rng() % 2 == 0;
    s.verts.push_back(Project(x0 - 0.1, y0 - 0.1, z, w, h));
    s.verts.push_back(Project(x0 + size, y0 + (flip ? size : 0.2), z + 0.1 * unit(rng), w, h));
    s.verts.push_back(Project(x0 + (flip ? 0.2 : size), y0 + size, z, w, h));
    const int last = static_cast<int>(s.verts.size()) - 1;
    const bool wind = rng() % 2 == 0;  // both orientations, for the back-face skipping
    s.faces.insert(s.faces.end(), {last - 2, wind ? last - 1 : last, wind ? last : last - 1});
  }
  for (const double back_sign : {0.0, 1.0, -1.0}) ExpectSameImages(s, w, h, back_sign);
}

TEST(DepthRenderKernels, VersionsAgreeOnImagesThatHoldDepthsAlready) {
  // Draw adds to the image: depths there already, and values a cleared image never holds. The
  // AVX2 version keeps an empty pixel as +inf while it draws out of order, so -0 (empty, yet
  // below every depth), +inf (it would come back empty), NaN and negative values must come out
  // as the portable version leaves them.
  if (!HasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: one version only";
  const int w = 97, h = 61;
  // Small triangles (drawn out of order) only, and triangles of every size.
  const Soup small = RandomSoup(21, w, h, 1500, 8.0), mixed = RandomSoup(22, w, h, 1500);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const float special : {0.0f, -0.0f, inf, -inf, nan, -700.0f}) {
    std::mt19937 rng(5);
    std::vector<float> before(static_cast<size_t>(w) * h, 0.0f);
    for (float& d : before) {
      const auto r = rng() % 100;
      d = r < 15 ? 300.0f + static_cast<float>(rng() % 3000) : r < 18 ? special : 0.0f;
    }
    for (const double back_sign : {0.0, 1.0}) {
      ExpectSameImages(small, w, h, back_sign, before);
      ExpectSameImages(mixed, w, h, back_sign, before);
    }
  }
}

TEST(DepthRenderKernels, ProjectionsAgreeBitForBit) {
  // Vertices in front, behind and on the camera plane, far outside the image (clamped bounds)
  // and so close to it that the projection overflows; counts that leave a tail of 1 to 3.
  if (!HasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: one version only";
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double r[9] = {0.36, -0.48, 0.8, 0.8, 0.6, 0.0, -0.48, 0.64, 0.6};
  const double t[3] = {0.01, -0.02, 0.7};
  for (const size_t n : {size_t{1}, size_t{4}, size_t{7}, size_t{1001}}) {
    std::vector<double> xyz(3 * n);
    for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = 0.3 * unit(rng);
    if (n > 4) {
      xyz[2] = -1.9;                               // behind the camera (camera z below 0)
      xyz[5] = -0.7 / 0.6, xyz[3] = xyz[4] = 0.0;  // camera z about 0: the projection overflows
      xyz[6] = 1e6;                                // far outside the image
    }
    std::vector<ProjectedVertex> a(n), b(n);
    const bool front_a =
        ProjectPortable(xyz.data(), n, r, t, 600, 610, 320, 240, 640, 480, a.data());
    const bool front_b = ProjectAvx2(xyz.data(), n, r, t, 600, 610, 320, 240, 640, 480, b.data());
    EXPECT_EQ(front_a, front_b) << n;
    for (size_t i = 0; i < n; ++i) {
      EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(ProjectedVertex)), 0) << n << " vertex " << i;
    }
  }
}

TEST(DepthRenderKernels, ReportsTheFirstFaceWithAnIndexOutOfRange) {
  const Soup s = RandomSoup(3, 32, 32, 10);
  std::vector<int> faces = s.faces;
  faces[3 * 6 + 1] = static_cast<int>(s.verts.size());
  std::vector<float> depth(32 * 32, 0.0f);
  int box[4] = {0, 0, -1, -1};
  EXPECT_EQ(SelectedDrawFaces()(s.verts.data(), static_cast<int>(s.verts.size()), faces.data(), 10,
                                0.0, 1.0, depth.data(), 32, 32, box, false),
            6);
  faces[3 * 6 + 1] = -1;
  EXPECT_EQ(DrawFacesPortable(s.verts.data(), static_cast<int>(s.verts.size()), faces.data(), 10,
                              0.0, 1.0, depth.data(), 32, 32, box, false),
            6);
}

}  // namespace
}  // namespace posebench::depth_render_kernels
