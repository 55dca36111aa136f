#include "metrics/vsd.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "core/error.h"
#include "metrics/vsd_kernels.h"

namespace posebench {

namespace {

// The smallest error e >= 0 before division with e / diameter >= tau, for a tau that is not NaN
// and a positive, finite diameter: the division rounds monotonically (a larger e never gives a
// smaller quotient), so for every e >= 0 or NaN, e >= RawThreshold(tau, diameter) exactly when
// e / diameter >= tau. Found by bisection over the bit patterns of the non-negative doubles,
// which order as their values (+inf reaches every tau that is not NaN).
double RawThreshold(double tau, double diameter) {
  const auto reaches = [&](double e) { return e / diameter >= tau; };
  if (reaches(0.0)) return 0.0;
  uint64_t lo = 0, hi = std::bit_cast<uint64_t>(HUGE_VAL);  // lo fails, hi reaches
  while (hi - lo > 1) {
    const uint64_t mid = lo + (hi - lo) / 2;
    (reaches(std::bit_cast<double>(mid)) ? hi : lo) = mid;
  }
  return std::bit_cast<double>(hi);
}

// Bounds of the pixels where a or b has a non-zero bit pattern; empty when there is none.
PixelRect NonZeroBounds(DepthImageView a, DepthImageView b) {
  PixelRect r;
  const int w = a.width;
  for (int y = 0; y < a.height; ++y) {
    const float* ra = a.data + static_cast<size_t>(y) * w;
    const float* rb = b.data + static_cast<size_t>(y) * w;
    uint32_t any = 0;
    for (int x = 0; x < w; ++x)
      any |= std::bit_cast<uint32_t>(ra[x]) | std::bit_cast<uint32_t>(rb[x]);
    if (any == 0) continue;
    int x1 = 0, x2 = w - 1;
    while ((std::bit_cast<uint32_t>(ra[x1]) | std::bit_cast<uint32_t>(rb[x1])) == 0) ++x1;
    while ((std::bit_cast<uint32_t>(ra[x2]) | std::bit_cast<uint32_t>(rb[x2])) == 0) --x2;
    r.Add(PixelRect{x1, y, x2, y});
  }
  return r;
}

}  // namespace

std::vector<double> Bop19VsdTaus() {
  // numpy's arange fill: a[0] = start, a[1] = start + step, delta = a[1] - a[0],
  // a[i] = start + i * delta.
  const double start = 0.05;
  const double delta = (start + 0.05) - start;
  std::vector<double> taus;
  for (int i = 0; start + i * delta < 0.51; ++i) taus.push_back(start + i * delta);
  return taus;
}

std::optional<double> Bop19VsdDelta(std::string_view dataset) {
  static constexpr std::pair<std::string_view, double> kDeltas[] = {
      {"hb", 15},    {"icbin", 15}, {"icmi", 15}, {"itodd", 5}, {"lm", 15},   {"lmo", 15},
      {"ruapc", 15}, {"tless", 15}, {"tudl", 15}, {"tyol", 15}, {"ycbv", 15}, {"hope", 15}};
  for (const auto& [name, delta] : kDeltas) {
    if (name == dataset) return delta;
  }
  return std::nullopt;
}

std::vector<double> VsdErrors(DepthImageView depth_est, DepthImageView depth_gt,
                              DepthImageView depth_test, const Intrinsics& intrinsics,
                              const VsdParams& params, PixelRect region) {
  const int w = depth_test.width, h = depth_test.height;
  POSEBENCH_CHECK(depth_est.width == w && depth_est.height == h && depth_gt.width == w &&
                  depth_gt.height == h);
  if (region.empty()) {
    // Only pixels where a render is non-zero can count: their bounds, found by a pass over the
    // bits of both images (a zero test a compiler vectorises; -0.0f is kept and then skipped
    // below like any zero), then the loop over them as for a given region.
    region = NonZeroBounds(depth_est, depth_gt);
    if (region.empty()) return std::vector<double>(params.taus.size(), 1.0);  // empty union
  } else {
    region.x1 = std::max(region.x1, 0);
    region.y1 = std::max(region.y1, 0);
    region.x2 = std::min(region.x2, w - 1);
    region.y2 = std::min(region.y2, h - 1);
  }
  // misc.Precomputer: pre_Xs = (xs - cx) / fx, pre_Ys = (ys - cy) / fy, float64.
  std::vector<double> pre_x(static_cast<size_t>(w));
  for (int x = region.x1; x <= region.x2; ++x) pre_x[x] = (x - intrinsics.cx) / intrinsics.fx;
  const float delta = static_cast<float>(params.delta);
  // The cost per tau counts the pixels of the intersection whose error |dist_gt - dist_est|
  // (over the diameter when normalised) is >= tau. The taus ascending (NaN ones apart: they count
  // none), an error counts for the first j of them, j the number it reaches (a NaN error: 0), so a
  // histogram of j gives every count in one pass: the k-th ascending tau costs the errors with
  // j > k. With a positive, finite diameter each tau is first turned into the smallest error
  // before division that reaches it (RawThreshold): the same counts without a division per pixel.
  const size_t nt = params.taus.size();
  std::vector<size_t> order;  // the taus that are not NaN, ascending
  for (size_t k = 0; k < nt; ++k) {
    if (!std::isnan(params.taus[k])) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return params.taus[a] < params.taus[b]; });
  const bool divide =
      params.normalized_by_diameter && !(params.diameter > 0 && params.diameter < HUGE_VAL);
  std::vector<double> thresholds;  // ascending with the taus
  for (const size_t k : order) {
    thresholds.push_back(params.normalized_by_diameter && !divide
                             ? RawThreshold(params.taus[k], params.diameter)
                             : params.taus[k]);
  }
  const size_t nth = thresholds.size();
  // hist[nth + 1] collects the pixels of the union outside the intersection (nth + 2: scratch).
  std::vector<int64_t> hist(nth + 3, 0);
  int64_t union_count = 0;
  vsd_kernels::PixelPass pass;
  pass.est = depth_est.data, pass.gt = depth_gt.data, pass.test = depth_test.data;
  pass.width = w;
  pass.x1 = region.x1, pass.y1 = region.y1, pass.x2 = region.x2, pass.y2 = region.y2;
  pass.pre_x = pre_x.data();
  pass.cy = intrinsics.cy, pass.fy = intrinsics.fy;
  pass.delta = delta;
  pass.thresholds = thresholds.data(), pass.n_thresholds = nth;
  pass.divide = divide, pass.diameter = params.diameter;
  static const vsd_kernels::PixelPassFn pixel_pass = vsd_kernels::SelectedPixelPass();
  pixel_pass(pass, hist.data(), &union_count);
  if (union_count == 0) return std::vector<double>(nt, 1.0);
  int64_t inter_count = 0;
  for (size_t j = 0; j <= nth; ++j) inter_count += hist[j];
  const int64_t comp_count = union_count - inter_count;
  std::vector<double> errors(nt);
  for (size_t k = 0; k < nt; ++k) {
    errors[k] = static_cast<double>(comp_count) / static_cast<double>(union_count);  // NaN taus
  }
  int64_t costs = inter_count - hist[0];  // errors reaching the smallest tau
  for (size_t i = 0; i < nth; ++i) {
    errors[order[i]] = static_cast<double>(costs + comp_count) / static_cast<double>(union_count);
    costs -= hist[i + 1];
  }
  return errors;
}

std::vector<uint8_t> VisibleMaskBop19(DepthImageView depth_model, DepthImageView depth_test,
                                      const Intrinsics& intrinsics, double delta) {
  const int w = depth_test.width, h = depth_test.height;
  POSEBENCH_CHECK(depth_model.width == w && depth_model.height == h);
  const float delta_f = static_cast<float>(delta);
  std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y) {
    const double pre_y = (y - intrinsics.cy) / intrinsics.fy;
    for (int x = 0; x < w; ++x) {
      const float dm = depth_model.at(x, y);
      if (dm == 0.0f) continue;
      const double pre_x = (x - intrinsics.cx) / intrinsics.fx;
      mask[static_cast<size_t>(y) * w + x] =
          vsd_kernels::VisibleBop19(vsd_kernels::DepthToDistance(pre_x, pre_y, dm),
                                    vsd_kernels::DepthToDistance(pre_x, pre_y, depth_test.at(x, y)),
                                    delta_f)
              ? 1
              : 0;
    }
  }
  return mask;
}

bool OverlappingSphereProjections(double radius, const Eigen::Vector3d& p1,
                                  const Eigen::Vector3d& p2) {
  if (p1.z() == 0 || p2.z() == 0) return false;
  const double dx = p1.x() / p1.z() - p2.x() / p2.z();
  const double dy = p1.y() / p1.z() - p2.y() / p2.z();
  const double proj_dist = std::sqrt(dx * dx + dy * dy);
  const double proj_dist_thresh = radius * (1.0 / p1.z() + 1.0 / p2.z());
  return proj_dist < proj_dist_thresh;
}

bool VsdCalculator::RenderKey::operator==(const RenderKey& o) const {
  return vertices == o.vertices && vertex_count == o.vertex_count && faces == o.faces &&
         face_count == o.face_count && pose.rotation == o.pose.rotation &&
         pose.translation == o.pose.translation && intrinsics.fx == o.intrinsics.fx &&
         intrinsics.fy == o.intrinsics.fy && intrinsics.cx == o.intrinsics.cx &&
         intrinsics.cy == o.intrinsics.cy && closed_surface == o.closed_surface;
}

void VsdCalculator::Forget() {
  est_key_.reset();
  gt_key_.reset();
}

const PixelRect& VsdCalculator::RenderOrReuse(DepthRenderer& renderer,
                                              std::optional<RenderKey>& key, const RenderKey& want,
                                              const std::vector<Eigen::Vector3d>& vertices,
                                              const std::vector<Eigen::Vector3i>& faces) {
  if (key && *key == want) {
    ++reused_;
    return renderer.bounds();
  }
  key.reset();  // a render that throws leaves no key behind
  const PixelRect& bounds =
      renderer.Render(vertices, faces, want.pose, want.intrinsics, 1000.0, want.closed_surface);
  key = want;
  ++drawn_;
  return bounds;
}

std::vector<double> VsdCalculator::Errors(const std::vector<Eigen::Vector3d>& vertices,
                                          const std::vector<Eigen::Vector3i>& faces,
                                          const Rigid3& est, const Rigid3& gt,
                                          DepthImageView depth_test_mm,
                                          const Intrinsics& intrinsics, const VsdParams& params,
                                          int closed_surface) {
  if (!OverlappingSphereProjections(0.5 * params.diameter, est.translation * 1000.0,
                                    gt.translation * 1000.0)) {
    return std::vector<double>(params.taus.size(), 1.0);
  }
  const int w = depth_test_mm.width, h = depth_test_mm.height;
  if (!est_ || est_->width() != w || est_->height() != h) {
    est_.emplace(w, h);
    gt_.emplace(w, h);
    Forget();
  }
  RenderKey want{vertices.data(), vertices.size(), faces.data(), faces.size(), est,
                 intrinsics,      closed_surface};
  PixelRect region = RenderOrReuse(*est_, est_key_, want, vertices, faces);
  want.pose = gt;
  region.Add(RenderOrReuse(*gt_, gt_key_, want, vertices, faces));
  if (region.empty()) return std::vector<double>(params.taus.size(), 1.0);
  return VsdErrors(est_->view(), gt_->view(), depth_test_mm, intrinsics, params, region);
}

}  // namespace posebench
