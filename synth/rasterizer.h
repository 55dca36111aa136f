// A z-buffered triangle rasteriser for the synthetic dataset's depth, label and colour images and
// for the visible fraction of every instance. Pinhole camera without distortion; pixel (x, y)
// samples the image point (x, y), the OpenCV convention that Intrinsics::Project follows (pixel
// centres at integer coordinates). Depth is the camera z of the surface at the pixel centre,
// interpolated perspective-correctly (1/z is linear in the image). Triangles are two-sided;
// triangles with a vertex closer than kNearZ are skipped (the scenes never come that close).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"
#include "loaders/models/mesh.h"

namespace posebench::synth {

inline constexpr double kNearZ = 0.05;  // metres

// Pixel bounds of a set of pixels, inclusive; empty when count == 0.
struct PixelBox {
  int x1 = 0, y1 = 0, x2 = -1, y2 = -1;
  int64_t count = 0;
  void Add(int x, int y);
};

class Rasterizer {
 public:
  Rasterizer(const Intrinsics& intrinsics, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }

  // The camera of the next Draw / Coverage calls (the buffers keep their size).
  void SetIntrinsics(const Intrinsics& intrinsics) { intrinsics_ = intrinsics; }
  // Direction towards a light, camera frame (normalised here). With a light, a face's shade is
  // 0.3 |cos(normal, viewing ray)| + 0.7 max(0, cos(normal facing the camera, light)); without
  // (the default, or a zero vector), |cos(normal, viewing ray)|.
  void SetLight(const Eigen::Vector3d& light_in_cam);
  // Resets depth to 0 (nothing), ids to 0 and shades to 0.
  void Clear();
  // Draws `mesh` placed by `cam_from_model` with depth test; pixels it wins take `id` (> 0) and
  // the face's shade (SetLight). With `only_empty`, only
  // pixels that nothing covers yet are drawn (a background that must not change what is
  // visible of the objects drawn before). Returns the pixels the mesh covers (its silhouette
  // inside the image, whatever the depth test decided), as Coverage() would.
  PixelBox Draw(const TriangleMesh& mesh, const Rigid3& cam_from_model, uint16_t id,
                bool only_empty = false);
  // The pixels the mesh covers when drawn alone (its silhouette inside the image), without
  // touching the buffers.
  PixelBox Coverage(const TriangleMesh& mesh, const Rigid3& cam_from_model);

  // Row-major buffers, width * height.
  const std::vector<float>& depth() const { return depth_; }
  const std::vector<uint16_t>& ids() const { return ids_; }
  const std::vector<float>& shade() const { return shade_; }
  // Pixels per id among `ids()` (index = id; size max_id + 1) and their bounds.
  std::vector<PixelBox> IdBoxes(int max_id) const;

 private:
  void NextToken();
  template <typename PixelFn>
  void Rasterize(const TriangleMesh& mesh, const Rigid3& cam_from_model, PixelFn&& on_pixel);

  Intrinsics intrinsics_;
  int width_;
  int height_;
  std::vector<float> depth_;
  std::vector<uint16_t> ids_;
  std::vector<float> shade_;
  std::vector<uint32_t> stamp_;  // Coverage(): pixel seen in the current call when == token_
  uint32_t token_ = 0;
  PixelBox dirty_;  // bounds of everything drawn since Clear()
  Eigen::Vector3d light_ = Eigen::Vector3d::Zero();
};

}  // namespace posebench::synth
