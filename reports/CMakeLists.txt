# Tables, statistics, figures and the report writers (used by the runner).
add_library(noisebench_reports STATIC
  src/anytime.cpp
  src/anytime_report.cpp
  src/anytime_writers.cpp
  src/dataset.cpp
  src/export_csv.cpp
  src/export_ioh.cpp
  src/figure_script.cpp
  src/figures.cpp
  src/gnuplot.cpp
  src/report.cpp
  src/report_html.cpp
  src/stats.cpp
  src/summary.cpp
  src/table_writers.cpp
  src/tables.cpp
  src/text.cpp
  src/timing.cpp)
add_library(noisebench::reports ALIAS noisebench_reports)
target_include_directories(noisebench_reports PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(noisebench_reports PUBLIC noisebench::core PRIVATE fmt::fmt)
