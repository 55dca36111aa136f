# reports/: every output a reader looks at, computed from results files; writers take a
# std::ostream. One sub-folder per kind of output, each a library (docs/architecture.md):
#   tables/  the Table model, its builders (objects, compare, paired, scene, stats, published
#            references) and writers (Markdown, LaTeX, CSV, JSON, HTML)   no OpenCV
#   plots/   accuracy-threshold curves (SVG; PNG through OpenCV)
#   figure/  the paper's qualitative figure (posebench visualize; OpenCV, meshes)
#   html/    the HTML report (tables, plots and the figure on one page)
# posebench_reports links all four.
add_subdirectory(tables)
add_subdirectory(plots)
add_subdirectory(figure)
add_subdirectory(html)

add_library(posebench_reports INTERFACE)
target_link_libraries(posebench_reports INTERFACE posebench_reports_html posebench_reports_figure
  posebench_reports_plots posebench_reports_tables)
posebench_install_interface(posebench_reports reports)
posebench_architecture_target(posebench_reports)
