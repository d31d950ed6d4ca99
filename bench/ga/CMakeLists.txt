noisebench_add_benchmark(bench_ga SOURCES bench_ga.cpp)
