#include "reports/html/html_report.h"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <fmt/format.h>

#include "core/version.h"
#include "reports/tables/table_writers.h"

namespace posebench {
namespace {

const char* PageCss() {
  return "body{font:14px/1.45 system-ui,Helvetica,Arial,sans-serif;color:#111;margin:24px;"
         "max-width:1500px}"
         "h1{font-size:22px;margin:0 0 4px}h2{font-size:18px;margin:28px 0 8px;"
         "border-bottom:1px solid #ccc;padding-bottom:4px}"
         "h3{font-size:15px;margin:16px 0 6px}"
         "dl.prov{display:grid;grid-template-columns:max-content auto;gap:2px 14px;margin:0}"
         "dl.prov dt{font-weight:600;color:#444}dl.prov dd{margin:0;font-family:monospace;"
         "word-break:break-all}"
         "div.plots{display:flex;flex-wrap:wrap;gap:12px}"
         "div.plots svg{border:1px solid #ddd;max-width:100%;height:auto}"
         "details{margin:6px 0}summary{cursor:pointer;font-weight:600}"
         "p.meta{color:#555;margin:0 0 12px}"
         "figure.frames{margin:0}figure.frames img{border:1px solid #ddd;max-width:100%}"
         "figcaption{font-size:12px;color:#444;max-width:420px}"
         "span.swatch{display:inline-block;width:12px;height:12px;margin-right:6px;"
         "vertical-align:middle;border-radius:2px}";
}

void Entry(std::ostream& out, const std::string& key, const std::string& value) {
  out << "<dt>" << HtmlEscape(key) << "</dt><dd>" << HtmlEscape(value.empty() ? "-" : value)
      << "</dd>\n";
}

void WriteProvenance(const MethodSet& methods, std::ostream& out) {
  out << "<h2 id=\"provenance\">Provenance</h2>\n";
  for (size_t f = 0; f < methods.files().size(); ++f) {
    const ResultsFile& file = methods.files()[f];
    const ResultsProvenance& p = file.provenance;
    out << "<h3>" << HtmlEscape(methods.paths()[f]) << "</h3>\n<dl class=\"prov\">\n";
    Entry(out, "dataset", p.dataset);
    Entry(out, "layout", p.layout);
    Entry(out, "frames", fmt::format("{} ({} frames)", p.frames, p.frame_count));
    Entry(out, "posebench version", p.posebench_version);
    Entry(out, "created", p.created);
    Entry(out, "command line", p.command_line);
    Entry(out, "max threshold", fmt::format("{} m", file.options.max_threshold));
    Entry(out, "AUC",
          fmt::format("{} (auc_kind {})", AucKindLabel(file.options.auc_kind),
                      AucKindName(file.options.auc_kind)));
    std::string diameters;
    for (const auto& [object, d] : file.options.diameter_m) {
      diameters += fmt::format("{}{} {:.4f} m", diameters.empty() ? "" : ", ", object, d);
    }
    const BootstrapOptions& boot = file.options.bootstrap;
    Entry(out, "bootstrap",
          boot.Enabled() ? fmt::format("{} resamples of {}{}, seed {}, {:g}% percentile intervals",
                                       boot.resamples, BootstrapUnitName(boot.unit),
                                       boot.unit == BootstrapUnit::kBlock
                                           ? fmt::format("s of {} frames", boot.block_frames)
                                           : std::string("s"),
                                       boot.seed, 100.0 * boot.confidence)
                         : std::string("none (no intervals)"));
    Entry(out, "diameters (for < 0.1d)", diameters.empty() ? "not recorded" : diameters);
    std::string sym;
    for (const std::string& o : file.options.symmetric.objects)
      sym += (sym.empty() ? "" : ", ") + o;
    Entry(out, "symmetric set", file.options.symmetric.name + (sym.empty() ? "" : ": " + sym));
    for (const MethodResult& m : file.methods) {
      Entry(out, "method " + m.name,
            fmt::format("spec {} | duplicate policy {} | {} estimates, {} duplicates, {} ignored, "
                        "{} invalid, {} missing frames",
                        m.spec, m.duplicate_policy, m.events.estimates, m.events.duplicates,
                        m.events.ignored_estimates, m.events.invalid_estimates,
                        m.events.missing_frames));
    }
    out << "</dl>\n";
  }
}

void WritePlots(const MethodSet& methods, const std::string& object, const PlotOptions& options,
                std::ostream& out) {
  out << "<div class=\"plots\">\n";
  for (PlotMetric metric : AllPlotMetrics()) {
    WriteSvg(BuildPlot(methods, metric, object, options), out, /*inline_svg=*/true);
  }
  out << "</div>\n";
}

// One bar per method of the ALL value of `metric`, with its bootstrap interval as an error bar
// when the file has one (docs/statistics.md). AUCs on a 0-100 axis, shares in percent.
void WriteAllBars(const MethodSet& methods, SummaryMetric metric, std::ostream& out) {
  constexpr double kW = 420, kH = 260, kL = 48, kT = 34, kB = 64, kR = 12;
  const double plot_w = kW - kL - kR, plot_h = kH - kT - kB;
  const double scale = IsAucMetric(metric) ? 1.0 : 100.0;
  const auto py = [&](double v) { return kT + plot_h * (1.0 - std::clamp(v / 100.0, 0.0, 1.0)); };
  out << fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 "
      "{0} {1}\" font-family=\"Helvetica, Arial, sans-serif\" role=\"img\" class=\"bars\">\n"
      "<title>{2} ALL</title>\n<rect width=\"{0}\" height=\"{1}\" fill=\"#ffffff\"/>\n"
      "<text x=\"{3}\" y=\"20\" font-size=\"14\" font-weight=\"bold\" "
      "text-anchor=\"middle\">{2}{4}, ALL</text>\n",
      kW, kH, HtmlEscape(SummaryMetricLabel(metric)), kW / 2, IsAucMetric(metric) ? "" : " (%)");
  for (int k = 0; k <= 100; k += 20) {
    out << fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.2f}\" x2=\"{2}\" y2=\"{1:.2f}\" stroke=\"#e0e0e0\"/>"
        "<text x=\"{3}\" y=\"{4:.2f}\" font-size=\"11\" text-anchor=\"end\">{5}</text>\n",
        kL, py(k), kL + plot_w, kL - 4, py(k) + 4, k);
  }
  const size_t n = methods.methods().size();
  const double slot = plot_w / static_cast<double>(std::max<size_t>(n, 1));
  for (size_t i = 0; i < n; ++i) {
    const ReportMethod& m = methods.methods()[i];
    const auto row = m.result.summary.rows.find(kAllObjects);
    if (row == m.result.summary.rows.end()) continue;
    const std::optional<double> value = SummaryMetricValue(row->second, metric);
    if (!value) continue;
    const double x = kL + slot * (static_cast<double>(i) + 0.2);
    const double cx = x + slot * 0.3;
    out << fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\">"
        "<title>{} {:.2f}</title></rect>\n",
        x, py(*value * scale), slot * 0.6, kT + plot_h - py(*value * scale), m.color,
        HtmlEscape(m.name), *value * scale);
    if (const auto ci = row->second.ci.find(metric); ci != row->second.ci.end()) {
      const double lo = py(ci->second.lo * scale), hi = py(ci->second.hi * scale);
      out << fmt::format(
          "<g stroke=\"#111111\" stroke-width=\"1.5\" class=\"errorbar\"><title>{:g}% CI "
          "[{:.2f}, {:.2f}]</title><line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" "
          "y2=\"{:.2f}\"/><line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\"/>"
          "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\"/></g>\n",
          100.0 * m.file->options.bootstrap.confidence, ci->second.lo * scale,
          ci->second.hi * scale, cx, lo, cx, hi, cx - 5, lo, cx + 5, lo, cx - 5, hi, cx + 5, hi);
    }
    out << fmt::format(
        "<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"11\" text-anchor=\"end\" "
        "transform=\"rotate(-30 {:.2f} {:.2f})\">{}</text>\n",
        cx, kT + plot_h + 14, cx, kT + plot_h + 14, HtmlEscape(m.name));
  }
  out << "</svg>\n";
}

}  // namespace

void WriteHtmlReport(const MethodSet& methods, const ReportOptions& options, std::ostream& out) {
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
      << HtmlEscape(options.title) << "</title>\n<style>" << PageCss() << TableCss()
      << "</style>\n</head>\n<body>\n";
  out << "<h1>" << HtmlEscape(options.title) << "</h1>\n<p class=\"meta\">posebench " << kVersion
      << " &middot; generated " << HtmlEscape(options.generated) << " &middot; "
      << methods.methods().size() << " method(s) from " << methods.files().size()
      << " results file(s); every number is computed from the results files.</p>\n";
  out << "<p class=\"meta\">";
  for (const ReportMethod& m : methods.methods()) {
    out << "<span class=\"swatch\" style=\"background:" << m.color << "\"></span>"
        << HtmlEscape(m.name) << " &nbsp; ";
  }
  out << "</p>\n";

  ObjectsTableOptions table_options;
  table_options.metrics = options.metrics;
  table_options.groups = options.groups;
  table_options.reference = options.reference;
  table_options.min_instances = options.min_instances;
  out << "<h2 id=\"accuracy\">Accuracy per object</h2>\n";
  WriteHtmlTables({BuildObjectsTable(methods, table_options)}, out);
  bool by_scene = options.by_scene;
  for (const ResultsFile& f : methods.files()) by_scene = by_scene || f.options.by_scene;
  if (by_scene) {
    out << "<h2 id=\"scenes\">Accuracy per scene</h2>\n";
    WriteHtmlTables({BuildSceneTable(methods, options.metrics, options.min_instances)}, out);
  }

  out << "<h2 id=\"all-bars\">ALL objects, with bootstrap intervals</h2>\n<p "
         "class=\"meta\">Error bars: each file's bootstrap percentile interval (evaluate "
         "--bootstrap; none for files without one). Curves below: shaded bands, the same "
         "resamples pointwise.</p>\n<div class=\"plots\">\n";
  for (SummaryMetric metric : options.metrics) WriteAllBars(methods, metric, out);
  out << "</div>\n";
  out << "<h2 id=\"curves\">Accuracy-threshold curves, ALL objects</h2>\n";
  WritePlots(methods, kAllObjects, options.plot, out);

  out << "<h2 id=\"statistics\">Instance statistics</h2>\n";
  WriteHtmlTables(BuildStatsTables(methods), out);

  if (options.dataset != nullptr) {
    out << "<h2 id=\"frames\">Worst and best frames</h2>\n<div class=\"plots\">\n";
    WriteHtmlFrameExamples(methods, *options.dataset, options.example_frames, 200, out);
    out << "</div>\n";
  }

  if (options.per_object_plots) {
    out << "<h2 id=\"per-object\">Curves per object</h2>\n";
    for (const std::string& object : methods.RowObjects()) {
      if (object == kAllObjects) continue;
      bool any = false;
      for (const ReportMethod& m : methods.methods()) {
        const auto it = m.result.summary.rows.find(object);
        any = any || (it != m.result.summary.rows.end() && it->second.n > 0);
      }
      if (!any) continue;
      out << "<details><summary>" << HtmlEscape(object) << "</summary>\n";
      WritePlots(methods, object, options.plot, out);
      out << "</details>\n";
    }
  }
  WriteProvenance(methods, out);
  out << "</body>\n</html>\n";
}

}  // namespace posebench
