#include "metrics/auc.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace posebench {
namespace {

// Finite distances <= max, sorted; entries above max, inf and NaN are failures.
std::vector<double> SortedFinite(std::span<const double> distances, double max_threshold) {
  std::vector<double> d;
  d.reserve(distances.size());
  for (double v : distances) {
    if (std::isfinite(v) && !(v > max_threshold)) d.push_back(v);
  }
  std::sort(d.begin(), d.end());
  return d;
}

}  // namespace

double VocapAuc(std::span<const double> distances, double max_threshold) {
  POSEBENCH_CHECK(max_threshold > 0.0);
  const size_t n = distances.size();
  if (n == 0) return 0.0;
  // After sorting, the finite entries come first; their accuracies are (1..m)/n.
  const std::vector<double> rec = SortedFinite(distances, max_threshold);
  const size_t m = rec.size();
  if (m == 0) return 0.0;
  std::vector<double> mrec(m + 2);
  std::vector<double> mpre(m + 2);
  mrec[0] = 0.0;
  mpre[0] = 0.0;
  for (size_t k = 0; k < m; ++k) {
    mrec[k + 1] = rec[k];
    mpre[k + 1] = static_cast<double>(k + 1) / static_cast<double>(n);
  }
  mrec[m + 1] = max_threshold;
  mpre[m + 1] = mpre[m];
  for (size_t i = 1; i < mpre.size(); ++i) mpre[i] = std::max(mpre[i], mpre[i - 1]);
  double ap = 0.0;
  for (size_t i = 1; i < mrec.size(); ++i) {
    if (mrec[i] != mrec[i - 1]) ap += (mrec[i] - mrec[i - 1]) * mpre[i];
  }
  return ap / max_threshold;
}

double ClosedFormAuc(std::span<const double> distances, double max_threshold) {
  POSEBENCH_CHECK(max_threshold > 0.0);
  const size_t n = distances.size();
  if (n == 0) return 0.0;
  const std::vector<double> d = SortedFinite(distances, max_threshold);
  if (d.empty()) return 0.0;
  double sum = 0.0;
  for (size_t k = 0; k + 1 < d.size(); ++k) sum += d[k];
  return (static_cast<double>(d.size()) - sum / max_threshold) / static_cast<double>(n);
}

double ExactAreaAuc(std::span<const double> distances, double max_threshold) {
  POSEBENCH_CHECK(max_threshold > 0.0);
  const size_t n = distances.size();
  if (n == 0) return 0.0;
  const std::vector<double> d = SortedFinite(distances, max_threshold);
  double area = 0.0;  // sum of (max - d_k): each entry's step of 1/n spans [d_k, max]
  for (double v : d) area += max_threshold - v;
  return area / (max_threshold * static_cast<double>(n));
}

const char* AucKindName(AucKind kind) {
  return kind == AucKind::kExactArea ? "exact-area" : "toolbox";
}

std::optional<AucKind> ParseAucKind(const std::string& name) {
  if (name == "toolbox") return AucKind::kToolbox;
  if (name == "exact-area") return AucKind::kExactArea;
  return std::nullopt;
}

const char* AucKindLabel(AucKind kind) {
  return kind == AucKind::kExactArea ? "AUC (exact area)" : "AUC (toolbox VOCap)";
}

double Auc(std::span<const double> distances, double max_threshold, AucKind kind) {
  return kind == AucKind::kExactArea ? ExactAreaAuc(distances, max_threshold)
                                     : VocapAuc(distances, max_threshold);
}

double AccuracyBelow(std::span<const double> distances, double threshold) {
  if (distances.empty()) return 0.0;
  size_t count = 0;
  for (double v : distances) count += (v < threshold) ? 1 : 0;
  return static_cast<double>(count) / static_cast<double>(distances.size());
}

std::vector<double> AccuracyAtThresholds(std::span<const double> distances,
                                         std::span<const double> thresholds) {
  POSEBENCH_CHECK(std::is_sorted(thresholds.begin(), thresholds.end()));
  std::vector<double> d;
  d.reserve(distances.size());
  for (double v : distances)
    d.push_back(std::isnan(v) ? std::numeric_limits<double>::infinity() : v);
  std::sort(d.begin(), d.end());
  std::vector<double> accuracy;
  accuracy.reserve(thresholds.size());
  const double n = static_cast<double>(d.size());
  for (double t : thresholds) {
    const auto end = std::upper_bound(d.begin(), d.end(), t);
    accuracy.push_back(d.empty() ? 0.0 : static_cast<double>(end - d.begin()) / n);
  }
  return accuracy;
}

std::vector<double> LinearThresholds(double max, int count) {
  POSEBENCH_CHECK(count >= 2);
  std::vector<double> t(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) t[static_cast<size_t>(i)] = max * i / (count - 1);
  return t;
}

}  // namespace posebench
