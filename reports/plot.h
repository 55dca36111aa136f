// Accuracy-threshold curves like the paper's figure, computed from per-instance errors in results
// files: for each threshold x, the share of ground-truth instances whose error is <= x (misses
// and invalid estimates never count as accurate). One curve per method, its AUC in the legend.
// Writers take a std::ostream: SVG written by hand, PNG through OpenCV (reports/plot_png.cc).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "reports/method_set.h"

namespace posebench {

enum class PlotMetric { kAdd, kAdds, kTranslation, kRotation, kProjection };
std::vector<PlotMetric> AllPlotMetrics();
const char* PlotMetricName(PlotMetric metric);  // file-name stem: add, adds, trans, rot, proj
// "add,adds,trans,rot,proj" (also "all"); UsageError otherwise.
std::vector<PlotMetric> ParsePlotMetrics(const std::string& text);

struct PlotOptions {
  double distance_max_m = 0.1;  // ADD, ADD-S, translation: the toolbox's 0.1 m
  double rotation_max_deg = 180.0;
  double projection_max_px = 50.0;
  int samples = 201;  // thresholds from 0 to max inclusive
};

struct PlotSeries {
  std::string label;  // "PoseCNN (AUC 57.4)"
  std::string color;  // "#rrggbb"
  std::vector<double> x;
  std::vector<double> y;  // accuracy in [0, 1]
};

struct Plot {
  std::string id;  // file stem, "adds_ALL"
  std::string title;
  std::string x_label;
  std::string y_label = "accuracy";
  double x_max = 0.1;
  std::vector<PlotSeries> series;
};

// One curve per method with instances of `object` (kAllObjects pools every instance). The AUC
// in the legend is the VOCap area over [0, x_max], x100; for ADD and ADD-S with the default
// 0.1 m it equals the tables' numbers.
Plot BuildPlot(const MethodSet& methods, PlotMetric metric, const std::string& object,
               const PlotOptions& options);

// A standalone SVG document (with the XML declaration) or, with `inline_svg`, an <svg> element
// to put inside HTML.
void WriteSvg(const Plot& plot, std::ostream& out, bool inline_svg = false);
// A PNG image (cv::imencode), `scale` times 640x420 pixels.
void WritePng(const Plot& plot, std::ostream& out, int scale = 2);

}  // namespace posebench
