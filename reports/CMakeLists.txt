# Tables, statistics, figures and the report writers (used by the runner).
file(GLOB _report_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(noisebench_reports STATIC ${_report_sources})
add_library(noisebench::reports ALIAS noisebench_reports)
target_include_directories(noisebench_reports PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(noisebench_reports PUBLIC noisebench::core PRIVATE fmt::fmt)
