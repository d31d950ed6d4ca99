noisebench_add_plugin(noisebench_ga SOURCES ga.cpp plugin.cpp)
target_include_directories(noisebench_ga PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
