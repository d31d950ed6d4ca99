cmake_minimum_required(VERSION 3.25)
project(noisebench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Benchmarking optimizers under noisy fitness evaluations")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NOISEBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NOISEBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(NOISEBENCH_WITH_MPI "Build MPI support when MPI is found" ON)

include(GNUInstallDirs)

# Build-tree layout mirrors the install layout so that the runner finds the
# bundled plugins relative to its own location in both.
set(NOISEBENCH_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/noisebench/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(NOISEBENCH_PLUGIN_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${NOISEBENCH_PLUGIN_SUBDIR}")

add_compile_options(-Wall -Wextra -Wpedantic)
include(cmake/Sanitizers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
# xsimd (header-only) for the Khepera simulator's lanes engine. Its CMake
# package would link xtl, which Debian's xsimd does not need: the headers do.
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)
find_package(benchmark REQUIRED)  # `noisebench bench` and bench/
if(NOISEBENCH_WITH_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(NoisebenchPlugin)

# Every in-tree plugin; tests and benchmarks depend on it.
add_custom_target(noisebench_all_plugins)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(reports)
add_subdirectory(runner)

if(NOISEBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(NOISEBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

include(cmake/Install.cmake OPTIONAL)
