// Area under the accuracy-threshold curve, exactly as the YCB-Video toolbox's
// plot_accuracy_keyframe.m and VOCap.m:
//   D(D > max) = inf  (strict: a distance of exactly max stays finite); d = sort(D); n = numel(d)
//   accuracy = (1..n)/n; keep the finite entries (rec = d, prec = accuracy)
//   mrec = [0; rec; max]; mpre = [0; prec; prec(end)]; mpre(i) = max(mpre(i), mpre(i-1))
//   i = find(mrec(2:end) ~= mrec(1:end-1)) + 1; ap = sum((mrec(i) - mrec(i-1)) .* mpre(i)) / max
// The toolbox hard-codes max = 0.1 m (the factor 10). All infinite, or empty, gives 0.
// Results here are fractions in [0, 1]; tables multiply by 100.
//
// Trap of the toolbox's procedure: the largest finite distance never counts (its step starts at
// d_m and the curve is held at prec(end) to max), so one instance at 4.6 cm scores 100.
// ExactAreaAuc is the area under the empirical curve itself, (1/max) * integral_0^max F(t) dt
// with F(t) = #{d_k <= t} / n, which counts every finite distance.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace posebench {

inline constexpr double kDefaultMaxThreshold = 0.1;  // metres

// The VOCap procedure, step by step as in the toolbox. NaN counts as +inf (a failure).
double VocapAuc(std::span<const double> distances, double max_threshold = kDefaultMaxThreshold);

// Closed form of the same value: with m finite sorted distances d_1..d_m among n,
//   AUC = (m - (1/max) * sum_{k=1}^{m-1} d_k) / n.
double ClosedFormAuc(std::span<const double> distances,
                     double max_threshold = kDefaultMaxThreshold);

// The area under the empirical accuracy curve: with m finite sorted distances d_1..d_m <= max
// among n, AUC = (m - (1/max) * sum_{k=1}^{m} d_k) / n. NaN counts as +inf.
double ExactAreaAuc(std::span<const double> distances, double max_threshold = kDefaultMaxThreshold);

// Which AUC a results file holds: the toolbox's VOCap (default) or the exact area.
enum class AucKind { kToolbox, kExactArea };
const char* AucKindName(AucKind kind);  // "toolbox" | "exact-area"
std::optional<AucKind> ParseAucKind(const std::string& name);
// The label shown next to every AUC: "AUC (toolbox VOCap)" | "AUC (exact area)".
const char* AucKindLabel(AucKind kind);
double Auc(std::span<const double> distances, double max_threshold, AucKind kind);

// Share of entries strictly below `threshold` (e.g. ADD-S < 2 cm); failures count in n.
double AccuracyBelow(std::span<const double> distances, double threshold);

// The accuracy-threshold curve: for each threshold, the share of entries <= threshold.
// Thresholds must be sorted ascending.
std::vector<double> AccuracyAtThresholds(std::span<const double> distances,
                                         std::span<const double> thresholds);

// `count` thresholds evenly spaced from 0 to max inclusive.
std::vector<double> LinearThresholds(double max, int count);

}  // namespace posebench
