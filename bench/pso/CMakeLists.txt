# bench_pso: the PSO plugin's cost per evaluation through the real plugin
# boundary, next to a hand-written loop of the same update rule and, when
# pagmo2 is installed (Debian: libpagmo-dev), pagmo2's own PSO in the same run.
noisebench_add_benchmark(bench_pso SOURCES bench_pso.cpp)
find_package(pagmo CONFIG QUIET)
if(pagmo_FOUND)
  target_link_libraries(bench_pso PRIVATE Pagmo::pagmo)
  target_compile_definitions(bench_pso PRIVATE NOISEBENCH_BENCH_PAGMO=1)
else()
  message(STATUS "bench_pso: pagmo2 not found, the pagmo2 comparison is not built")
endif()
