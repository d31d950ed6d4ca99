noisebench_add_benchmark(bench_swarm
  SOURCES bench_swarm.cpp
  LIBRARIES noisebench_khepera_problem noisebench_khepera_sim)
