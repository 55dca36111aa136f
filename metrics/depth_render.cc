#include "metrics/depth_render.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace posebench {

DepthRenderer::DepthRenderer(int width, int height) : width_(width), height_(height) {
  POSEBENCH_CHECK(width > 0 && height > 0);
  depth_.assign(static_cast<size_t>(width) * height, 0.0f);
}

int ClosedSurfaceOrientation(const std::vector<Eigen::Vector3d>& vertices,
                             const std::vector<Eigen::Vector3i>& faces) {
  if (faces.empty()) return 0;
  const int n = static_cast<int>(vertices.size());
  // Vertices at the same position are one (a mesh split at texture seams is still closed): the
  // canonical id of each is the first index of its position in lexicographic order.
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  const auto less = [&](int a, int b) {
    const Eigen::Vector3d &p = vertices[static_cast<size_t>(a)],
                          &q = vertices[static_cast<size_t>(b)];
    return p.x() != q.x() ? p.x() < q.x() : p.y() != q.y() ? p.y() < q.y() : p.z() < q.z();
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> id(static_cast<size_t>(n));
  for (size_t k = 0; k < order.size(); ++k) {
    const bool same = k > 0 && vertices[static_cast<size_t>(order[k])] ==
                                   vertices[static_cast<size_t>(order[k - 1])];
    id[static_cast<size_t>(order[k])] = same ? id[static_cast<size_t>(order[k - 1])] : order[k];
  }
  std::vector<uint64_t> edges;
  edges.reserve(3 * faces.size());
  // Connected components of the faces (by their welded corners): each closed component must be
  // oriented the same way. A component oriented inward inside a mesh whose total volume is
  // positive (a part appended with its faces turned over) would otherwise lose its front faces.
  std::vector<int> parent(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) parent[static_cast<size_t>(i)] = i;
  const auto root = [&](int v) {
    while (parent[static_cast<size_t>(v)] != v) {
      parent[static_cast<size_t>(v)] = parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
      v = parent[static_cast<size_t>(v)];
    }
    return v;
  };
  for (const Eigen::Vector3i& f : faces) {
    for (int k = 0; k < 3; ++k) {
      if (f[k] < 0 || f[k] >= n) return 0;
    }
    const int a = id[static_cast<size_t>(f[0])], b = id[static_cast<size_t>(f[1])],
              c = id[static_cast<size_t>(f[2])];
    if (a == b || b == c || a == c) return 0;
    const int g[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      edges.push_back(static_cast<uint64_t>(g[k]) << 32 | static_cast<uint32_t>(g[(k + 1) % 3]));
    }
    for (const int other : {b, c}) {
      const int ra = root(a), ro = root(other);
      if (ra != ro) parent[static_cast<size_t>(ro)] = ra;
    }
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return 0;  // used twice
  for (const uint64_t e : edges) {
    const uint64_t reverse = (e & 0xffffffffu) << 32 | e >> 32;
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return 0;  // an open edge
  }
  // Six times the signed volume of each component.
  std::vector<double> volume6(static_cast<size_t>(n), 0.0);
  std::vector<char> has_faces(static_cast<size_t>(n), 0);
  for (const Eigen::Vector3i& f : faces) {
    const size_t r = static_cast<size_t>(root(id[static_cast<size_t>(f[0])]));
    volume6[r] += vertices[f[0]].dot(vertices[f[1]].cross(vertices[f[2]]));
    has_faces[r] = 1;
  }
  int sign = 0;
  for (int v = 0; v < n; ++v) {
    if (!has_faces[static_cast<size_t>(v)]) continue;  // not the root of a component with faces
    const double vol = volume6[static_cast<size_t>(v)];
    if (!(std::abs(vol) > 0) || !std::isfinite(vol)) return 0;  // flat (or not finite)
    const int s = vol > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return 0;  // components oriented both ways
    sign = s;
  }
  return sign;
}

const PixelRect& DepthRenderer::Render(const std::vector<Eigen::Vector3d>& vertices,
                                       const std::vector<Eigen::Vector3i>& faces,
                                       const Rigid3& cam_from_model, const Intrinsics& intrinsics,
                                       double depth_scale, int closed_surface) {
  Clear();
  return Draw(vertices, faces, cam_from_model, intrinsics, depth_scale, closed_surface);
}

const PixelRect& DepthRenderer::Clear() {
  // Only the rectangle of the previous image can hold anything.
  for (int y = bounds_.y1; y <= bounds_.y2; ++y) {
    float* row = depth_.data() + static_cast<size_t>(y) * width_;
    std::fill(row + bounds_.x1, row + bounds_.x2 + 1, 0.0f);
  }
  bounds_ = PixelRect();
  return bounds_;
}

const PixelRect& DepthRenderer::Draw(const std::vector<Eigen::Vector3d>& vertices,
                                     const std::vector<Eigen::Vector3i>& faces,
                                     const Rigid3& cam_from_model, const Intrinsics& intrinsics,
                                     double depth_scale, int closed_surface) {
  const size_t n = vertices.size();
  verts_.resize(n);
  bool all_in_front = true;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c = cam_from_model * vertices[i];
    // Pixel (x, y) samples the image point (x + 0.5, y + 0.5): shifted by half a pixel, the
    // samples are the integer points. iz = 1/z, 0 marks a vertex at z <= 0.
    // The integer samples a vertex's coordinates round to, clamped to [-1, width] and
    // [-1, height]: a triangle's sample bounds are then integer minima and maxima (ceil and
    // floor commute with them), clipped to the image as the doubles were. A projection that is
    // not finite (z > 0 so small that x / z overflows) marks the vertex as skipped, like one at
    // z <= 0 (its triangles' weights would be NaN).
    verts_[i] = {0.0, 0.0, 0.0, 0, 0, 0, 0};
    all_in_front = all_in_front && c.z() > 0;
    if (c.z() > 0) {
      const Eigen::Vector2d p = intrinsics.Project(c);
      const double u = p.x() - 0.5, v = p.y() - 0.5;
      if (!std::isfinite(u) || !std::isfinite(v)) {
        all_in_front = false;
        continue;
      }
      const double wx = width_, hy = height_;
      verts_[i] = {u,
                   v,
                   1.0 / c.z(),
                   static_cast<int>(std::clamp(std::ceil(u), -1.0, wx)),
                   static_cast<int>(std::clamp(std::floor(u), -1.0, wx)),
                   static_cast<int>(std::clamp(std::ceil(v), -1.0, hy)),
                   static_cast<int>(std::clamp(std::floor(v), -1.0, hy))};
    }
  }
  const int n_vertices = static_cast<int>(n);
  // Back faces skipped (see Render): with fx, fy > 0 the projection keeps a triangle's
  // orientation, and one counter-clockwise seen from outside (closed_surface +1) has a negative
  // signed area in image coordinates (y down) when it faces the camera.
  // A matrix that is no rotation (a BOP CSV row used as written, eval/bop19.h) keeps the
  // surface closed; one with a negative determinant (a reflection) turns its orientation over,
  // and a singular one flattens it: no skipping then.
  const double det = cam_from_model.rotation.determinant();
  const double back_sign = (closed_surface == 1 || closed_surface == -1) && all_in_front &&
                                   intrinsics.fx > 0 && intrinsics.fy > 0 && det != 0.0 &&
                                   std::isfinite(det)
                               ? static_cast<double>(closed_surface) * (det > 0 ? 1.0 : -1.0)
                               : 0.0;
  const int max_x = width_ - 1, max_y = height_ - 1;
  for (const Eigen::Vector3i& f : faces) {
    POSEBENCH_CHECK(f[0] >= 0 && f[1] >= 0 && f[2] >= 0 && f[0] < n_vertices && f[1] < n_vertices &&
                    f[2] < n_vertices);
    const Vertex& q0 = verts_[f[0]];
    const Vertex& q1 = verts_[f[1]];
    const Vertex& q2 = verts_[f[2]];
    if (!(q0.iz > 0 && q1.iz > 0 && q2.iz > 0)) continue;
    // The integer samples inside the triangle's bounds, clipped to the image; most triangles of
    // a fine mesh hold none or a few.
    const int x_lo = std::max(0, std::min({q0.cu, q1.cu, q2.cu}));
    const int x_hi = std::min(max_x, std::max({q0.fu, q1.fu, q2.fu}));
    if (x_lo > x_hi) continue;
    const int y_lo = std::max(0, std::min({q0.cv, q1.cv, q2.cv}));
    const int y_hi = std::min(max_y, std::max({q0.fv, q1.fv, q2.fv}));
    if (y_lo > y_hi) continue;
    const double area = (q1.u - q0.u) * (q2.v - q0.v) - (q1.v - q0.v) * (q2.u - q0.u);
    if (!(std::abs(area) >= 1e-12)) continue;  // degenerate (or not finite)
    if (back_sign * area > 0) continue;        // facing away, on a closed surface
    // Barycentric weights as edge functions over the signed area, written as a + b x + e y;
    // 1/z is affine in them (perspective-correct interpolation).
    const double inv_area = 1.0 / area;
    const double a0 = (q1.u * q2.v - q2.u * q1.v) * inv_area;
    const double b0 = (q1.v - q2.v) * inv_area;
    const double e0 = (q2.u - q1.u) * inv_area;
    const double a1 = (q2.u * q0.v - q0.u * q2.v) * inv_area;
    const double b1 = (q2.v - q0.v) * inv_area;
    const double e1 = (q0.u - q2.u) * inv_area;
    constexpr double kEps = -1e-9;  // edges inclusive
    // Wide triangles: each row's span from the weights (w = c + slope x >= kEps bounds x on one
    // side), with one pixel of slack; narrow ones test every sample of the bounds.
    const bool spans = x_hi - x_lo > 3;
    const double slopes[3] = {b0, b1, -b0 - b1};
    double inv_slopes[3] = {0, 0, 0};
    if (spans) {
      for (int k = 0; k < 3; ++k) inv_slopes[k] = slopes[k] != 0 ? 1.0 / slopes[k] : 0.0;
    }
    int tx1 = width_, tx2 = -1, ty1 = height_, ty2 = -1;  // the pixels written, bounds
    for (int y = y_lo; y <= y_hi; ++y) {
      const double c0w = a0 + e0 * y, c1w = a1 + e1 * y;
      int xa = x_lo, xb = x_hi;
      if (spans) {
        const double cs[3] = {c0w, c1w, 1.0 - c0w - c1w};
        double lo = x_lo, hi = x_hi;
        for (int k = 0; k < 3; ++k) {
          if (slopes[k] > 0) {
            lo = std::max(lo, (kEps - cs[k]) * inv_slopes[k]);
          } else if (slopes[k] < 0) {
            hi = std::min(hi, (kEps - cs[k]) * inv_slopes[k]);
          } else if (cs[k] < kEps) {
            hi = lo - 3;
          }
        }
        if (hi < lo - 2) continue;
        xa = std::max(x_lo, static_cast<int>(std::floor(lo)) - 1);
        xb = std::min(x_hi, static_cast<int>(std::ceil(hi)) + 1);
      }
      float* row = depth_.data() + static_cast<size_t>(y) * width_;
      bool any = false;
      int first = 0, last = 0;
      // The weights at (xa, y), then one step in x at a time.
      double w0 = c0w + b0 * xa, w1 = c1w + b1 * xa;
      if (spans) {
        for (int x = xa; x <= xb; ++x, w0 += b0, w1 += b1) {
          const double w2 = 1.0 - w0 - w1;
          if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
          const float z = static_cast<float>(depth_scale / (w0 * q0.iz + w1 * q1.iz + w2 * q2.iz));
          float& d = row[x];
          d = (d == 0.0f || z < d) ? z : d;
          if (!any) first = x;
          any = true;
          last = x;
        }
      } else {
        // The same without branches: a narrow triangle's few samples are in or out
        // unpredictably, and a mispredicted branch costs more than the arithmetic. A sample
        // with a NaN weight counts as inside, as the test w < kEps above lets it in.
        for (int x = xa; x <= xb; ++x, w0 += b0, w1 += b1) {
          const double w2 = 1.0 - w0 - w1;
          const bool inside = !(w0 < kEps) & !(w1 < kEps) & !(w2 < kEps);
          const double denom = w0 * q0.iz + w1 * q1.iz + w2 * q2.iz;
          const float z = static_cast<float>(depth_scale / (inside ? denom : 1.0));
          float& d = row[x];
          d = (inside & ((d == 0.0f) | (z < d))) ? z : d;
          first = (inside & !any) ? x : first;
          last = inside ? x : last;
          any |= inside;
        }
      }
      if (any) {
        tx1 = std::min(tx1, first);
        tx2 = std::max(tx2, last);
        ty1 = std::min(ty1, y);
        ty2 = y;
      }
    }
    if (ty2 >= 0) bounds_.Add(PixelRect{tx1, ty1, tx2, ty2});
  }
  return bounds_;
}

}  // namespace posebench
