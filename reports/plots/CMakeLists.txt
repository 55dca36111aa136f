# Accuracy-threshold curves: SVG (plot.cc), PNG through OpenCV (plot_png.cc).
posebench_library(posebench_reports_plots
  SRCS plot.cc plot_png.cc
  DEPS posebench_reports_tables posebench_metrics posebench_core posebench_opencv fmt::fmt)
posebench_install_library(posebench_reports_plots reports_plots)

posebench_test(reports_plots_test
  SRCS plot_test.cc
  DEPS posebench_reports_plots)
