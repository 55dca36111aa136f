#include "synth/rasterizer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace posebench::synth {

void PixelBox::Add(int x, int y) {
  if (count == 0) {
    x1 = x2 = x;
    y1 = y2 = y;
  } else {
    x1 = std::min(x1, x);
    x2 = std::max(x2, x);
    y1 = std::min(y1, y);
    y2 = std::max(y2, y);
  }
  ++count;
}

Rasterizer::Rasterizer(const Intrinsics& intrinsics, int width, int height)
    : intrinsics_(intrinsics), width_(width), height_(height) {
  POSEBENCH_CHECK(width > 0 && height > 0);
  const size_t n = static_cast<size_t>(width) * height;
  depth_.assign(n, 0.0f);
  ids_.assign(n, 0);
  shade_.assign(n, 0.0f);
  stamp_.assign(n, 0);
}

void Rasterizer::SetLight(const Eigen::Vector3d& light_in_cam) {
  const double norm = light_in_cam.norm();
  light_ = norm > 0 ? Eigen::Vector3d(light_in_cam / norm) : Eigen::Vector3d::Zero();
}

void Rasterizer::Clear() {
  // Only the rectangle drawn into since the last Clear() can hold anything.
  if (dirty_.count > 0) {
    for (int y = dirty_.y1; y <= dirty_.y2; ++y) {
      const size_t begin = static_cast<size_t>(y) * width_ + dirty_.x1;
      const size_t end = static_cast<size_t>(y) * width_ + dirty_.x2 + 1;
      std::fill(depth_.begin() + begin, depth_.begin() + end, 0.0f);
      std::fill(ids_.begin() + begin, ids_.begin() + end, uint16_t{0});
      std::fill(shade_.begin() + begin, shade_.begin() + end, 0.0f);
    }
  }
  dirty_ = PixelBox();
}

// Calls on_pixel(index, x, y, z, shade) for every pixel centre inside a projected triangle
// (edges inclusive, so a pixel on a shared edge may be visited twice).
template <typename PixelFn>
void Rasterizer::Rasterize(const TriangleMesh& mesh, const Rigid3& cam_from_model,
                           PixelFn&& on_pixel) {
  std::vector<Eigen::Vector3d> cam(mesh.vertices.size());
  std::vector<Eigen::Vector2d> px(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    cam[i] = cam_from_model * mesh.vertices[i];
    px[i] = cam[i].z() > kNearZ ? intrinsics_.Project(cam[i]) : Eigen::Vector2d(0, 0);
  }
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& c0 = cam[f[0]];
    const Eigen::Vector3d& c1 = cam[f[1]];
    const Eigen::Vector3d& c2 = cam[f[2]];
    if (c0.z() <= kNearZ || c1.z() <= kNearZ || c2.z() <= kNearZ) continue;
    const Eigen::Vector2d& p0 = px[f[0]];
    const Eigen::Vector2d& p1 = px[f[1]];
    const Eigen::Vector2d& p2 = px[f[2]];
    const double area =
        (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p1.y() - p0.y()) * (p2.x() - p0.x());
    if (std::abs(area) < 1e-12) continue;
    const int x_lo = std::max(0, static_cast<int>(std::ceil(std::min({p0.x(), p1.x(), p2.x()}))));
    const int x_hi =
        std::min(width_ - 1, static_cast<int>(std::floor(std::max({p0.x(), p1.x(), p2.x()}))));
    const int y_lo = std::max(0, static_cast<int>(std::ceil(std::min({p0.y(), p1.y(), p2.y()}))));
    const int y_hi =
        std::min(height_ - 1, static_cast<int>(std::floor(std::max({p0.y(), p1.y(), p2.y()}))));
    if (x_lo > x_hi || y_lo > y_hi) continue;
    const Eigen::Vector3d normal = (c1 - c0).cross(c2 - c0);
    const Eigen::Vector3d centroid = c0 + c1 + c2;
    const double facing = normal.dot(centroid) / (normal.norm() * centroid.norm());
    float face_shade = static_cast<float>(std::abs(facing));
    if (light_.squaredNorm() > 0) {
      // The normal turned towards the camera (faces are two-sided), lit by a directional light.
      const double lit = -(facing > 0 ? 1.0 : -1.0) * normal.dot(light_) / normal.norm();
      face_shade = static_cast<float>(0.3 * std::abs(facing) + 0.7 * std::max(0.0, lit));
    }
    // Barycentric weights as edge functions divided by the signed area; 1/z is affine in them.
    const double inv_area = 1.0 / area;
    const double iz0 = 1.0 / c0.z(), iz1 = 1.0 / c1.z(), iz2 = 1.0 / c2.z();
    // w0 = ((p1 - p) x (p2 - p)) / area etc., written as a + b x + c y.
    const double a0 = (p1.x() * p2.y() - p2.x() * p1.y()) * inv_area;
    const double b0 = (p1.y() - p2.y()) * inv_area;
    const double e0 = (p2.x() - p1.x()) * inv_area;
    const double a1 = (p2.x() * p0.y() - p0.x() * p2.y()) * inv_area;
    const double b1 = (p2.y() - p0.y()) * inv_area;
    const double e1 = (p0.x() - p2.x()) * inv_area;
    constexpr double kEps = -1e-9;
    dirty_.Add(x_lo, y_lo);
    dirty_.Add(x_hi, y_hi);
    for (int y = y_lo; y <= y_hi; ++y) {
      // The row's span: each weight is affine in x, w = c + slope x >= kEps bounds x on one side.
      const double c0w = a0 + e0 * y, c1w = a1 + e1 * y;
      const double cs[3] = {c0w, c1w, 1.0 - c0w - c1w};
      const double slopes[3] = {b0, b1, -b0 - b1};
      double lo = x_lo, hi = x_hi;
      for (int k = 0; k < 3; ++k) {
        if (slopes[k] > 0) {
          lo = std::max(lo, (kEps - cs[k]) / slopes[k]);
        } else if (slopes[k] < 0) {
          hi = std::min(hi, (kEps - cs[k]) / slopes[k]);
        } else if (cs[k] < kEps) {
          hi = lo - 1;
        }
      }
      // One pixel of slack on each side; the exact test below decides.
      const int xa = std::max(x_lo, static_cast<int>(std::floor(lo)) - 1);
      const int xb = std::min(x_hi, static_cast<int>(std::ceil(hi)) + 1);
      for (int x = xa; x <= xb; ++x) {
        const double w0 = a0 + b0 * x + e0 * y;
        const double w1 = a1 + b1 * x + e1 * y;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
        const double z = 1.0 / (w0 * iz0 + w1 * iz1 + w2 * iz2);
        on_pixel(static_cast<size_t>(y) * width_ + x, x, y, z, face_shade);
      }
    }
  }
}

PixelBox Rasterizer::Draw(const TriangleMesh& mesh, const Rigid3& cam_from_model, uint16_t id,
                          bool only_empty) {
  POSEBENCH_CHECK(id > 0);
  NextToken();
  PixelBox cover;
  Rasterize(mesh, cam_from_model, [&](size_t i, int x, int y, double z, float shade) {
    if (stamp_[i] != token_) {
      stamp_[i] = token_;
      cover.Add(x, y);
    }
    const float zf = static_cast<float>(z);
    if (depth_[i] == 0.0f || (!only_empty && zf < depth_[i]) ||
        (only_empty && ids_[i] == id && zf < depth_[i])) {
      depth_[i] = zf;
      ids_[i] = id;
      shade_[i] = shade;
    }
  });
  return cover;
}

void Rasterizer::NextToken() {
  if (++token_ == 0) {  // wrapped: forget every old stamp
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    token_ = 1;
  }
}

PixelBox Rasterizer::Coverage(const TriangleMesh& mesh, const Rigid3& cam_from_model) {
  NextToken();
  PixelBox box;
  Rasterize(mesh, cam_from_model, [&](size_t i, int x, int y, double, float) {
    if (stamp_[i] != token_) {
      stamp_[i] = token_;
      box.Add(x, y);
    }
  });
  return box;
}

std::vector<PixelBox> Rasterizer::IdBoxes(int max_id) const {
  std::vector<PixelBox> boxes(max_id + 1);
  if (dirty_.count == 0) return boxes;
  for (int y = dirty_.y1; y <= dirty_.y2; ++y) {
    for (int x = dirty_.x1; x <= dirty_.x2; ++x) {
      const int id = ids_[static_cast<size_t>(y) * width_ + x];
      if (id <= max_id) boxes[id].Add(x, y);
    }
  }
  return boxes;
}

}  // namespace posebench::synth
