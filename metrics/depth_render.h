// Depth images of a triangle mesh by a z-buffer rasteriser on the CPU, with the pixel
// conventions of bop_toolkit's OpenGL renderers (bop_toolkit_lib/rendering/renderer_py.py and
// renderer_vispy.py, the renderers pose_error.vsd renders with):
// - the projection matrix _calc_calib_proj(K, 0, 0, w, h, near, far) maps a camera point to the
//   window coordinate u = fx x / z + cx (v likewise, the image flipped upright), and OpenGL
//   samples a pixel at its centre, so pixel (x, y) samples the image point (x + 0.5, y + 0.5);
// - the depth written is the eye-space z of the surface at that sample (the fragment shader
//   writes v_eye_depth = -eye.z to a float32 colour buffer), interpolated perspective-correctly;
//   0 where no triangle covers the pixel;
// - no back-face culling (bop_toolkit keeps it disabled), nearest surface wins (depth test);
// - near and far planes at the extremes of the model's bounding box in z: nothing of a model
//   in front of the camera is clipped. Triangles with a vertex at z <= 0 (or whose projection is
//   not finite) are skipped here (the OpenGL projection is degenerate for a model reaching
//   behind the camera).
// Where this can differ from the GPU: the GPU transforms vertices in float32, this code in
// double (depth differs in the last float bits), and a pixel centre exactly on a silhouette edge
// may be covered here (edges are inclusive) and not by OpenGL's top-left rule, or the reverse
// (docs/metrics.md, "VSD", measures it).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"
#include "metrics/depth_render_kernels.h"

namespace posebench {

// Inclusive pixel bounds; empty when x2 < x1.
struct PixelRect {
  int x1 = 0, y1 = 0, x2 = -1, y2 = -1;
  bool empty() const { return x2 < x1 || y2 < y1; }
  void Add(int x, int y) {
    if (empty()) {
      x1 = x2 = x;
      y1 = y2 = y;
      return;
    }
    x1 = x < x1 ? x : x1;
    x2 = x > x2 ? x : x2;
    y1 = y < y1 ? y : y1;
    y2 = y > y2 ? y : y2;
  }
  void Add(const PixelRect& other) {
    if (other.empty()) return;
    Add(other.x1, other.y1);
    Add(other.x2, other.y2);
  }
};

// A depth image: row-major width * height floats, 0 = no surface.
struct DepthImageView {
  const float* data = nullptr;
  int width = 0;
  int height = 0;
  float at(int x, int y) const { return data[static_cast<size_t>(y) * width + x]; }
};

// Whether a mesh is a closed, consistently oriented surface, for DepthRenderer's back-face
// skipping: +1 when every edge (between vertex positions: vertices at one position count as one,
// as at a mesh's texture seams) is used by exactly two faces, once in each direction, and the
// signed volume of every connected component is positive (faces counter-clockwise seen from
// outside); -1 the same with negative volumes (faces oriented inward); 0 otherwise (an open or
// non-manifold mesh, a face with a repeated or out-of-range index, a component of zero volume,
// components oriented both ways, as a part appended turned over or a solid with a cavity).
// O(F log F): compute it once per mesh.
int ClosedSurfaceOrientation(const std::vector<Eigen::Vector3d>& vertices,
                             const std::vector<Eigen::Vector3i>& faces);

class DepthRenderer {
 public:
  DepthRenderer(int width, int height);

  // The version of the face loop this process runs: "avx2" or "sse2" ("scalar" off x86-64);
  // POSEBENCH_SIMD=sse2 forces the portable one (metrics/depth_render_kernels.h).
  static const char* KernelName();

  int width() const { return width_; }
  int height() const { return height_; }

  // Renders the mesh (vertices in the model frame, faces 0-based indices; e.g. a TriangleMesh's
  // `vertices` and `faces`) placed by `cam_from_model`, seen by `intrinsics`, into depth()
  // (replacing the previous image). The stored depth is the camera z times `depth_scale`
  // (1000 renders millimetres, bop_toolkit's unit, from a mesh and pose in metres), rounded to
  // float. Returns the bounds of the non-zero pixels. Face indices must be in range
  // (POSEBENCH_CHECK).
  // `closed_surface`: ClosedSurfaceOrientation(vertices, faces) (computed once per mesh by the
  // caller), or 0. When it is +1 or -1, every vertex is in front of the camera (z > 0, a finite
  // projection) and fx, fy > 0, the triangles facing away from the camera are skipped: on a
  // closed, consistently oriented surface seen from outside that does not intersect itself, a
  // ray meets a front face before any back face, so the image is the same (a back face nearest
  // could only tie a front face at a shared silhouette edge, within float rounding). A scanned
  // mesh can intersect itself slightly: ycbv's 002_master_chef_can changes 8 pixels in 300
  // renders, by at most 0.061 mm (docs/metrics.md). Otherwise every triangle is drawn.
  const PixelRect& Render(const std::vector<Eigen::Vector3d>& vertices,
                          const std::vector<Eigen::Vector3i>& faces, const Rigid3& cam_from_model,
                          const Intrinsics& intrinsics, double depth_scale = 1.0,
                          int closed_surface = 0);
  // Scenes of several meshes: Clear() empties the image, each Draw() adds a mesh with the depth
  // test (Render is Clear then Draw); both return the bounds of all non-zero pixels so far.
  const PixelRect& Clear();
  const PixelRect& Draw(const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3i>& faces, const Rigid3& cam_from_model,
                        const Intrinsics& intrinsics, double depth_scale = 1.0,
                        int closed_surface = 0);

  const std::vector<float>& depth() const { return depth_; }
  DepthImageView view() const { return {depth_.data(), width_, height_}; }
  // Bounds of the non-zero pixels of depth().
  const PixelRect& bounds() const { return bounds_; }

 private:
  int width_;
  int height_;
  std::vector<float> depth_;
  PixelRect bounds_;
  std::vector<depth_render_kernels::ProjectedVertex> verts_;  // scratch: the vertices projected
};

}  // namespace posebench
