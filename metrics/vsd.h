// Visible Surface Discrepancy (VSD, Hodan, Michel et al., ECCV 2018) exactly as bop_toolkit's
// pose_error.vsd computes it (bop_toolkit_lib/pose_error.py @ cea62d65), with the "step" pixel
// cost and the BOP19 visibility masks (visibility.py, visib_mode "bop19"):
// - distance images from depth as misc.depth_im_to_dist_im_fast: pixel (x, y) of depth d is at
//   distance sqrt((((x - cx) / fx) d)^2 + (((y - cy) / fy) d)^2 + d^2), in double;
// - visib_gt = dist_gt > 0 and (float(dist_gt) - float(dist_test) <= delta, in float32, or
//   dist_test == 0); visib_est = (dist_est > 0 and (the same test with dist_est)) or
//   (visib_gt and dist_est > 0);
// - e(tau) = (#{inter : |dist_gt - dist_est| / diameter >= tau} + |union| - |inter|) / |union|,
//   1 for every tau when the union is empty.
// Units are those of the depth images; bop_toolkit works in millimetres (depth PNG times
// depth_scale, models and translations in mm, delta 15 mm, diameter from models_info.json), and
// the float32 visibility test makes the unit matter: pass millimetres to get its numbers.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"
#include "metrics/depth_render.h"

namespace posebench {

// scripts/eval_calc_errors.py's vsd_taus, list(np.arange(0.05, 0.51, 0.05)): 0.05 + i * 0.05,
// i = 0 ... 9, as numpy's arange fills them (0.15000000000000002, 0.35000000000000003, ...).
std::vector<double> Bop19VsdTaus();
// eval_calc_errors.py's vsd_deltas, millimetres: 15 for hb, icbin, icmi, lm, lmo, ruapc, tless,
// tudl, tyol, ycbv, hope; 5 for itodd; nullopt for any other name.
std::optional<double> Bop19VsdDelta(std::string_view dataset);

struct VsdParams {
  double delta = 15.0;  // visibility tolerance, depth units (mm)
  std::vector<double> taus = Bop19VsdTaus();
  bool normalized_by_diameter = true;  // eval_calc_errors.py: vsd_normalized_by_diameter
  double diameter = 0.0;               // depth units (mm); used when normalized_by_diameter
};

// pose_error.vsd on rendered depth images: `depth_est` and `depth_gt` the model rendered at the
// estimated and the ground-truth pose, `depth_test` the test image's depth, all of one size
// (POSEBENCH_CHECK). Returns one error per tau. Only pixels inside `region` are read: pass the
// union of the bounds of the non-zero pixels of depth_est and depth_gt (outside it both are 0
// and no pixel counts), or leave it empty: the bounds of the pixels where depth_est or depth_gt is
// non-zero are then found first (a fast pass over both images), the same errors either way.
// A region of the whole image reads every pixel, as bop_toolkit's numpy code does.
std::vector<double> VsdErrors(DepthImageView depth_est, DepthImageView depth_gt,
                              DepthImageView depth_test, const Intrinsics& intrinsics,
                              const VsdParams& params, PixelRect region = {});

// visibility.estimate_visib_mask_gt(dist_test, dist_model, delta, visib_mode="bop19") with the
// distance images of misc.depth_im_to_dist_im_fast, as scripts/calc_gt_info.py computes the
// visible mask of a ground-truth instance (delta 15 mm there): 1 = visible, row-major.
std::vector<uint8_t> VisibleMaskBop19(DepthImageView depth_model, DepthImageView depth_test,
                                      const Intrinsics& intrinsics, double delta);

// misc.overlapping_sphere_projections: whether the projections of two spheres of `radius`
// centred at p1 and p2 (camera frame) overlap, approximately; false when a z is 0.
// eval_calc_errors.py sets every VSD error to 1 without rendering when they do not (radius =
// diameter / 2, the centres the estimated and the ground-truth translations).
bool OverlappingSphereProjections(double radius, const Eigen::Vector3d& p1,
                                  const Eigen::Vector3d& p2);

// VSD of one estimate as eval_calc_errors.py computes it: 1 for every tau when the sphere
// projections do not overlap, else the model rendered at both poses (DepthRenderer, bop_toolkit's
// conventions) and VsdErrors. The mesh and the poses in metres (posebench's unit), `depth_test_mm`
// and the params in millimetres (bop_toolkit's); depths are rendered in millimetres. Keeps two
// renderers, sized to the test image on first use.
// Each renderer keeps its image for the next call: a call that passes the same vertex and face
// vectors (the same objects, by address and size), the same pose (bit for bit) and intrinsics
// and a test image of the same size as that render reuses it instead of drawing it again (the
// estimates of one ground truth share its render, an estimate matched to several ground truths
// its own); the errors are the same either way. Call Forget() after changing a mesh in place.
class VsdCalculator {
 public:
  // `closed_surface`: ClosedSurfaceOrientation(vertices, faces), computed once per mesh, lets
  // the renders skip back faces (DepthRenderer::Render; the same images unless the mesh
  // intersects itself); 0 draws every face.
  std::vector<double> Errors(const std::vector<Eigen::Vector3d>& vertices,
                             const std::vector<Eigen::Vector3i>& faces, const Rigid3& est,
                             const Rigid3& gt, DepthImageView depth_test_mm,
                             const Intrinsics& intrinsics, const VsdParams& params,
                             int closed_surface = 0);
  // Renders nothing is reused from.
  void Forget();
  // The renderers of the last call that rendered (their depth images, millimetres).
  const DepthRenderer* est_renderer() const { return est_ ? &*est_ : nullptr; }
  const DepthRenderer* gt_renderer() const { return gt_ ? &*gt_ : nullptr; }
  // How many renders the calls so far drew and reused.
  int64_t renders_drawn() const { return drawn_; }
  int64_t renders_reused() const { return reused_; }

  // What a renderer's image shows: that mesh at that pose, seen by those intrinsics.
  struct RenderKey {
    const void* vertices = nullptr;
    size_t vertex_count = 0;
    const void* faces = nullptr;
    size_t face_count = 0;
    Rigid3 pose;
    Intrinsics intrinsics;
    int closed_surface = 0;
    bool operator==(const RenderKey& o) const;
  };

 private:
  const PixelRect& RenderOrReuse(DepthRenderer& renderer, std::optional<RenderKey>& key,
                                 const RenderKey& want,
                                 const std::vector<Eigen::Vector3d>& vertices,
                                 const std::vector<Eigen::Vector3i>& faces);
  std::optional<DepthRenderer> est_, gt_;
  std::optional<RenderKey> est_key_, gt_key_;
  int64_t drawn_ = 0, reused_ = 0;
};

}  // namespace posebench
