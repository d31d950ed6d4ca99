noisebench_add_plugin(noisebench_functions SOURCES functions.cpp plugin.cpp)
target_include_directories(noisebench_functions PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

# The same functions as a plain static library, for benchmarks that compare a
# call through the plugin boundary with a raw inline call.
add_library(noisebench_functions_impl STATIC functions.cpp)
target_link_libraries(noisebench_functions_impl PUBLIC noisebench::sdk)
target_include_directories(noisebench_functions_impl PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
