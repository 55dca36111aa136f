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

const char* DepthRenderer::KernelName() {
  const char* name = nullptr;
  depth_render_kernels::SelectedDrawFaces(&name);
  return name;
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
  // Pixel (x, y) samples the image point (x + 0.5, y + 0.5): shifted by half a pixel, the
  // samples are the integer points. iz = 1/z, 0 marks a vertex at z <= 0.
  // The integer samples a vertex's coordinates round to, clamped to [-1, width] and
  // [-1, height]: a triangle's sample bounds are then integer minima and maxima (ceil and
  // floor commute with them), clipped to the image as the doubles were. A projection that is
  // not finite (z > 0 so small that x / z overflows) marks the vertex as skipped, like one at
  // z <= 0 (its triangles' weights would be NaN).
  static const depth_render_kernels::ProjectFn project = depth_render_kernels::SelectedProject();
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  double r[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[3 * i + j] = cam_from_model.rotation(i, j);
  }
  const bool all_in_front = project(vertices.empty() ? nullptr : vertices.front().data(), n, r,
                                    cam_from_model.translation.data(), intrinsics.fx, intrinsics.fy,
                                    intrinsics.cx, intrinsics.cy, width_, height_, verts_.data());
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
  // The faces, by the kernel this CPU runs (metrics/depth_render_kernels.h; the same image
  // whichever).
  static const depth_render_kernels::DrawFacesFn draw_faces =
      depth_render_kernels::SelectedDrawFaces();
  static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int));
  int box[4] = {bounds_.x1, bounds_.y1, bounds_.x2, bounds_.y2};
  // Every pixel written is within bounds_ (Clear zeroes them): with empty bounds the image holds
  // +0 only.
  const long bad_face = draw_faces(
      verts_.data(), n_vertices, faces.empty() ? nullptr : faces.front().data(), faces.size(),
      back_sign, depth_scale, depth_.data(), width_, height_, box, bounds_.empty());
  bounds_ = PixelRect{box[0], box[1], box[2], box[3]};
  POSEBENCH_CHECK(bad_face < 0);  // a face index out of range
  return bounds_;
}

}  // namespace posebench
