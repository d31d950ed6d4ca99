noisebench_add_plugin(noisebench_functions SOURCES functions.cpp plugin.cpp)
target_include_directories(noisebench_functions PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# The same functions as a plain static library, for benchmarks that compare a
# call through the plugin boundary with a raw inline call.
add_library(noisebench_functions_impl STATIC functions.cpp)
target_link_libraries(noisebench_functions_impl PUBLIC noisebench::sdk)
target_include_directories(noisebench_functions_impl PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

# Every loop of the functions starts on a 64-byte boundary. Their per-point
# loops are a few dozen bytes long. In a build where sphere's inner loop
# straddled a 64-byte line, a noise-free sphere-30 batch of 20 took 87 ns
# through the plugin (bench_evaluation); aligned, it took 65-71 ns in builds
# with different code around it.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(noisebench_functions PRIVATE -falign-loops=64)
  target_compile_options(noisebench_functions_impl PRIVATE -falign-loops=64)
endif()
