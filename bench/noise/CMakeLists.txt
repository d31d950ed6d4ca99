# Cost per noisy value of every noise model, through the real plugin loader.
noisebench_add_benchmark(bench_noise SOURCES bench_noise.cpp)
