# bench_evaluation: the Objective's evaluation path (plugin boundary, budget,
# checks, noise stack) against the same values computed in an inline loop.
noisebench_add_benchmark(bench_evaluation SOURCES bench_evaluation.cpp)
# Its loops start on 64-byte boundaries, as the functions plugin's do
# (plugins/problems/functions/CMakeLists.txt), so that the inline loop it
# compares against moves less with the code linked around it.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(bench_evaluation PRIVATE -falign-loops=64)
endif()
