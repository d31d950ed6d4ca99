# bench_evaluation: the Objective's evaluation path (plugin boundary, budget,
# checks, noise stack) against the same values computed in an inline loop.
noisebench_add_benchmark(bench_evaluation SOURCES bench_evaluation.cpp)
