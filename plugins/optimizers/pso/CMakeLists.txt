# The PSO family (pso, pso_min, pso_avg): one library, three components.
noisebench_add_plugin(noisebench_pso SOURCES pso.cpp plugin.cpp)
target_include_directories(noisebench_pso PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
