#include "synth/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>

#include "core/error.h"
#include "synth/random.h"

namespace posebench::synth {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRevolutionSegments = 40;

// Extents in mm from the table (measured on the real points.xyz).
constexpr std::array<std::array<double, 3>, 21> kExtentsMm = {{
    {102, 102, 140},  // 002_master_chef_can
    {72, 164, 213},   // 003_cracker_box
    {49, 94, 176},    // 004_sugar_box
    {67, 67, 102},    // 005_tomato_soup_can
    {97, 66, 191},    // 006_mustard_bottle
    {85, 85, 33},     // 007_tuna_fish_can
    {138, 128, 39},   // 008_pudding_box
    {89, 101, 30},    // 009_gelatin_box
    {101, 59, 83},    // 010_potted_meat_can
    {109, 178, 37},   // 011_banana
    {149, 144, 242},  // 019_pitcher_base
    {102, 68, 250},   // 021_bleach_cleanser
    {160, 160, 55},   // 024_bowl
    {116, 93, 81},    // 025_mug
    {184, 187, 57},   // 035_power_drill
    {104, 103, 206},  // 036_wood_block
    {96, 201, 15},    // 037_scissors
    {21, 121, 19},    // 040_large_marker
    {120, 171, 39},   // 051_large_clamp
    {209, 164, 36},   // 052_extra_large_clamp
    {52, 78, 51},     // 061_foam_brick
}};

constexpr std::array<std::array<double, 3>, 21> kColors = {{
    {0.20, 0.35, 0.75}, {0.80, 0.15, 0.12}, {0.92, 0.85, 0.35}, {0.85, 0.20, 0.15},
    {0.95, 0.80, 0.10}, {0.30, 0.45, 0.70}, {0.55, 0.35, 0.20}, {0.85, 0.25, 0.35},
    {0.25, 0.35, 0.65}, {0.95, 0.85, 0.25}, {0.25, 0.50, 0.85}, {0.90, 0.90, 0.85},
    {0.80, 0.20, 0.15}, {0.75, 0.15, 0.15}, {0.15, 0.55, 0.55}, {0.80, 0.65, 0.40},
    {0.30, 0.40, 0.80}, {0.10, 0.10, 0.10}, {0.90, 0.45, 0.10}, {0.20, 0.20, 0.20},
    {0.85, 0.20, 0.25},
}};

// Accumulates triangles; Append() places a part with a rigid transform.
class Builder {
 public:
  int Add(const Eigen::Vector3d& v) {
    mesh_.vertices.push_back(v);
    return static_cast<int>(mesh_.vertices.size()) - 1;
  }
  void Tri(int a, int b, int c) { mesh_.faces.emplace_back(a, b, c); }
  void Quad(int a, int b, int c, int d) {
    Tri(a, b, c);
    Tri(a, c, d);
  }
  void Append(const TriangleMesh& part,
              const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
              const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
    const int base = static_cast<int>(mesh_.vertices.size());
    for (const Eigen::Vector3d& v : part.vertices) mesh_.vertices.push_back(rotation * v + offset);
    for (const Eigen::Vector3i& f : part.faces)
      mesh_.faces.push_back(f + Eigen::Vector3i::Constant(base));
  }
  TriangleMesh Take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
};

// Joins consecutive rings of vertex indices (a ring of one vertex is an apex) with triangles and
// quads, `segments` around; shared by the lathe and the tube.
void StitchRings(const std::vector<std::vector<int>>& rings, int segments, Builder& b) {
  for (size_t i = 0; i + 1 < rings.size(); ++i) {
    const std::vector<int>& r0 = rings[i];
    const std::vector<int>& r1 = rings[i + 1];
    for (int s = 0; s < segments; ++s) {
      const int t = (s + 1) % segments;
      if (r0.size() == 1 && r1.size() == 1) continue;
      if (r0.size() == 1) {
        b.Tri(r0[0], r1[s], r1[t]);
      } else if (r1.size() == 1) {
        b.Tri(r0[s], r1[0], r0[t]);
      } else {
        b.Quad(r0[s], r1[s], r1[t], r0[t]);
      }
    }
  }
}

// Axis-aligned box centred on `center`.
TriangleMesh Box(const Eigen::Vector3d& size,
                 const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  Builder b;
  const Eigen::Vector3d h = size / 2;
  int v[8];
  for (int i = 0; i < 8; ++i) {
    v[i] = b.Add(center + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                          (i & 4) ? h.z() : -h.z()));
  }
  b.Quad(v[0], v[2], v[3], v[1]);  // -z
  b.Quad(v[4], v[5], v[7], v[6]);  // +z
  b.Quad(v[0], v[1], v[5], v[4]);  // -y
  b.Quad(v[2], v[6], v[7], v[3]);  // +y
  b.Quad(v[0], v[4], v[6], v[2]);  // -x
  b.Quad(v[1], v[3], v[7], v[5]);  // +x
  return b.Take();
}

// Surface of revolution about z: the profile (r, z) runs from the axis to the axis; points with
// r == 0 become a single vertex (no degenerate triangles).
TriangleMesh Lathe(const std::vector<Eigen::Vector2d>& profile,
                   int segments = kRevolutionSegments) {
  Builder b;
  std::vector<std::vector<int>> rings;
  for (const Eigen::Vector2d& p : profile) {
    std::vector<int> ring;
    if (p.x() <= 0.0) {
      ring.push_back(b.Add({0.0, 0.0, p.y()}));
    } else {
      for (int s = 0; s < segments; ++s) {
        const double a = 2 * kPi * s / segments;
        ring.push_back(b.Add({p.x() * std::cos(a), p.x() * std::sin(a), p.y()}));
      }
    }
    rings.push_back(std::move(ring));
  }
  StitchRings(rings, segments, b);
  return b.Take();
}

// Tube of radius radii[i] around the planar centre line `centre[i]` (plane normal `binormal`);
// ends with a non-zero radius are capped.
TriangleMesh Tube(const std::vector<Eigen::Vector3d>& centre, const std::vector<double>& radii,
                  const Eigen::Vector3d& binormal, int segments = 16) {
  Builder b;
  const size_t n = centre.size();
  std::vector<std::vector<int>> rings;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d tangent =
        (centre[std::min(i + 1, n - 1)] - centre[i == 0 ? 0 : i - 1]).normalized();
    const Eigen::Vector3d normal = binormal.cross(tangent).normalized();
    std::vector<int> ring;
    if (radii[i] <= 0.0) {
      ring.push_back(b.Add(centre[i]));
    } else {
      for (int s = 0; s < segments; ++s) {
        const double a = 2 * kPi * s / segments;
        ring.push_back(
            b.Add(centre[i] + radii[i] * (std::cos(a) * normal + std::sin(a) * binormal)));
      }
    }
    rings.push_back(std::move(ring));
  }
  StitchRings(rings, segments, b);
  for (size_t end : {size_t{0}, n - 1}) {
    if (rings[end].size() == 1) continue;
    const int c = b.Add(centre[end]);
    for (int s = 0; s < segments; ++s) b.Tri(c, rings[end][s], rings[end][(s + 1) % segments]);
  }
  return b.Take();
}

// A closed can: cylinder of radius r, height h, with a small rim at both ends.
TriangleMesh Can(double r, double h) {
  const double rim = 0.03 * r;
  return Lathe({{0, 0}, {r - rim, 0}, {r, rim}, {r, h - rim}, {r - rim, h}, {0, h}});
}

// A bottle: body, shoulder, neck and cap.
TriangleMesh Bottle(double r, double h, double neck_r) {
  return Lathe({{0, 0},
                {r * 0.95, 0},
                {r, 0.05 * h},
                {r, 0.62 * h},
                {r * 0.8, 0.75 * h},
                {neck_r, 0.84 * h},
                {neck_r, 0.90 * h},
                {neck_r * 0.6, h},
                {0, h}});
}

// An open shell of revolution (bowl, mug): the outer profile from the bottom centre to the rim,
// then the inner profile back to the inner bottom centre, `thickness` inside.
TriangleMesh SphericalBowl(double rim_radius, double height, double thickness) {
  const double sphere_r = (rim_radius * rim_radius + height * height) / (2 * height);
  std::vector<Eigen::Vector2d> profile;
  const double top_angle = std::asin(rim_radius / sphere_r);
  const int steps = 10;
  for (int i = 0; i <= steps; ++i) {  // outer surface, bottom (z = 0) to rim (z = height)
    const double a = top_angle * i / steps;
    profile.emplace_back(sphere_r * std::sin(a), sphere_r - sphere_r * std::cos(a));
  }
  const double inner_r = sphere_r - thickness;
  const double inner_top = std::asin(std::min(1.0, (rim_radius - thickness) / inner_r));
  for (int i = steps; i >= 0; --i) {  // inner surface, rim to bottom
    const double a = inner_top * i / steps;
    profile.emplace_back(inner_r * std::sin(a), sphere_r - inner_r * std::cos(a));
  }
  return Lathe(profile);
}

TriangleMesh CupShell(double r, double h, double wall) {
  return Lathe({{0, 0}, {r, 0}, {r, h}, {r - wall, h}, {r - wall, wall * 1.5}, {0, wall * 1.5}});
}

// A handle: a half ring in the x-z plane on the +x side of a body of radius `body_r`.
TriangleMesh Handle(double body_r, double reach, double z_low, double z_high, double thickness) {
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radii;
  const double zc = (z_low + z_high) / 2;
  const double half = (z_high - z_low) / 2;
  const int steps = 14;
  for (int i = 0; i <= steps; ++i) {
    const double a = -kPi / 2 + kPi * i / steps;
    centre.emplace_back(body_r - thickness + (reach + thickness) * std::cos(a), 0.0,
                        zc + half * std::sin(a));
    radii.push_back(thickness / 2);
  }
  return Tube(centre, radii, Eigen::Vector3d::UnitY());
}

// The banana: a capsule bent along a circular arc in the x-y plane, closing to points at the ends.
TriangleMesh Banana() {
  std::vector<Eigen::Vector3d> centre;
  std::vector<double> radii;
  const double arc_r = 0.1, half_angle = 0.65, tube_r = 0.02;
  const int steps = 24;
  for (int i = 0; i <= steps; ++i) {
    const double u = static_cast<double>(i) / steps;  // 0..1 along the spine
    const double a = -half_angle + 2 * half_angle * u;
    centre.emplace_back(arc_r * std::cos(a), arc_r * std::sin(a), 0.0);
    const double e = std::abs(2 * u - 1);  // 0 mid, 1 at the ends
    radii.push_back(tube_r * std::pow(std::max(0.0, 1 - std::pow(e, 4)), 0.25));
  }
  return Tube(centre, radii, Eigen::Vector3d::UnitZ());
}

TriangleMesh RotatedBox(const Eigen::Vector3d& size, const Eigen::Vector3d& center,
                        double angle_z) {
  Builder b;
  b.Append(Box(size), Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
           center);
  return b.Take();
}

// A rectangular ring (finger loop of the scissors) in the x-y plane.
void AddLoop(Builder& b, const Eigen::Vector3d& center, double w, double h, double bar, double t) {
  b.Append(Box({w, bar, t}, center + Eigen::Vector3d(0, (h - bar) / 2, 0)));
  b.Append(Box({w, bar, t}, center - Eigen::Vector3d(0, (h - bar) / 2, 0)));
  b.Append(Box({bar, h - 2 * bar, t}, center + Eigen::Vector3d((w - bar) / 2, 0, 0)));
  b.Append(Box({bar, h - 2 * bar, t}, center - Eigen::Vector3d((w - bar) / 2, 0, 0)));
}

TriangleMesh Scissors() {
  Builder b;
  b.Append(RotatedBox({0.012, 0.11, 0.004}, {-0.006, 0.05, 0}, 0.06));
  b.Append(RotatedBox({0.012, 0.11, 0.004}, {0.006, 0.05, 0}, -0.06));
  AddLoop(b, {-0.024, -0.045, 0}, 0.045, 0.05, 0.008, 0.006);
  AddLoop(b, {0.024, -0.045, 0}, 0.045, 0.05, 0.008, 0.006);
  b.Append(Box({0.02, 0.03, 0.008}, {0, -0.008, 0}));
  return b.Take();
}

// A clamp: a C-shaped frame (two jaws and a spine) plus a handle bar, flat in the x-y plane.
TriangleMesh Clamp(double jaw_length, double spine_length, double handle_length) {
  Builder b;
  const double bar = 0.022, t = 0.03;
  b.Append(Box({bar, spine_length, t}, {0, 0, 0}));
  b.Append(Box({jaw_length, bar, t}, {jaw_length / 2, (spine_length - bar) / 2, 0}));
  b.Append(Box({jaw_length, bar, t}, {jaw_length / 2, -(spine_length - bar) / 2, 0}));
  b.Append(Box({handle_length, bar * 1.3, t * 0.8}, {-handle_length / 2, -spine_length * 0.25, 0}));
  return b.Take();
}

TriangleMesh PowerDrill() {
  Builder b;
  b.Append(Box({0.15, 0.065, 0.055}, {0.0, 0.06, 0}));     // body (barrel along x)
  b.Append(Box({0.045, 0.11, 0.045}, {-0.03, -0.02, 0}));  // grip
  b.Append(Box({0.09, 0.035, 0.057}, {-0.03, -0.09, 0}));  // battery
  TriangleMesh chuck = Can(0.018, 0.04);
  b.Append(chuck, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(),
           {0.075, 0.06, 0});
  return b.Take();
}

TriangleMesh RawShape(int class_index) {
  switch (class_index) {
    case 1:
      return Can(0.051, 0.14);
    case 2:
      return Box({0.072, 0.164, 0.213});
    case 3:
      return Box({0.049, 0.094, 0.176});
    case 4:
      return Can(0.0335, 0.102);
    case 5:
      return Bottle(0.045, 0.19, 0.012);
    case 6:
      return Can(0.0425, 0.033);
    case 7:
      return Box({0.138, 0.128, 0.039});
    case 8:
      return Box({0.089, 0.101, 0.030});
    case 9: {
      Builder b;
      b.Append(Box({0.101, 0.059, 0.075}, {0, 0, 0.0375}));
      b.Append(Box({0.095, 0.053, 0.008}, {0, 0, 0.079}));
      return b.Take();
    }
    case 10:
      return Banana();
    case 11: {
      Builder b;
      b.Append(Lathe({{0, 0}, {0.055, 0}, {0.06, 0.1}, {0.06, 0.2}, {0.05, 0.24}, {0, 0.24}}));
      b.Append(Handle(0.058, 0.03, 0.08, 0.22, 0.02));
      return b.Take();
    }
    case 12:
      return Bottle(0.05, 0.25, 0.015);
    case 13:
      return SphericalBowl(0.08, 0.055, 0.004);
    case 14: {
      Builder b;
      b.Append(CupShell(0.0465, 0.081, 0.004));
      b.Append(Handle(0.0465, 0.02, 0.015, 0.068, 0.012));
      return b.Take();
    }
    case 15:
      return PowerDrill();
    case 16:
      return Box({0.104, 0.103, 0.206});
    case 17:
      return Scissors();
    case 18: {
      Builder b;
      TriangleMesh marker = Lathe({{0, 0}, {0.0095, 0}, {0.0095, 0.1}, {0.006, 0.115}, {0, 0.121}});
      b.Append(marker, Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix());
      return b.Take();
    }
    case 19:
      return Clamp(0.09, 0.12, 0.07);
    case 20:
      return Clamp(0.16, 0.11, 0.09);
    case 21:
      return Box({0.052, 0.078, 0.051});
    default:
      POSEBENCH_CHECK_MSG(false, "class index out of range");
  }
}

}  // namespace

Eigen::Vector3d YcbvExtentMm(int class_index) {
  POSEBENCH_CHECK(class_index >= 1 && class_index <= 21);
  const auto& e = kExtentsMm[class_index - 1];
  return {e[0], e[1], e[2]};
}

Eigen::Vector3d ShapeColor(int class_index) {
  POSEBENCH_CHECK(class_index >= 1 && class_index <= 21);
  const auto& c = kColors[class_index - 1];
  return {c[0], c[1], c[2]};
}

Eigen::Vector3d ShapeTexture(int class_index, const Eigen::Vector3d& x_in_model) {
  const Eigen::Vector3d base = ShapeColor(class_index);
  const double height_m = YcbvExtentMm(class_index).z() / 1000.0;
  Eigen::Vector3d rgb = base;
  if (std::abs(x_in_model.z()) < 0.2 * height_m) {
    const Eigen::Vector3d accent = Eigen::Vector3d::Ones() * 0.9 - base * 0.7;
    rgb = 0.35 * base + 0.65 * accent;
  }
  const auto cell = [](double v) { return static_cast<long>(std::floor(v / 0.01)); };
  const bool odd = ((cell(x_in_model.x()) + cell(x_in_model.y()) + cell(x_in_model.z())) & 1) != 0;
  return rgb * (odd ? 0.9 : 1.0);
}

TriangleMesh MakeYcbvShape(int class_index) {
  TriangleMesh mesh = RawShape(class_index);
  Eigen::Vector3d lo = mesh.vertices.front(), hi = mesh.vertices.front();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const Eigen::Vector3d scale = (YcbvExtentMm(class_index) / 1000.0).cwiseQuotient(hi - lo);
  for (Eigen::Vector3d& v : mesh.vertices) v = (v - centre).cwiseProduct(scale);
  return mesh;
}

std::vector<Eigen::Vector3d> SampleSurface(const TriangleMesh& mesh, int count, uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    total += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
    cumulative.push_back(total);
  }
  POSEBENCH_CHECK(total > 0.0);
  Rng rng(seed);
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.Uniform() * total;
    size_t k = std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin();
    k = std::min(k, cumulative.size() - 1);
    const Eigen::Vector3i& f = mesh.faces[k];
    const double s = std::sqrt(rng.Uniform()), t = rng.Uniform();
    points.push_back((1 - s) * mesh.vertices[f[0]] + s * (1 - t) * mesh.vertices[f[1]] +
                     s * t * mesh.vertices[f[2]]);
  }
  return points;
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (p - (a + ab * v + ac * w)).norm();
}

}  // namespace posebench::synth
