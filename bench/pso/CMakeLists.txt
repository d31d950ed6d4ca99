# bench_pso: the PSO plugin's cost per evaluation through the real plugin
# boundary, next to a hand-written loop of the same update rule.
noisebench_add_benchmark(bench_pso SOURCES bench_pso.cpp)
