# A third-party noisebench plugin, built against an installed noisebench:
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/noisebench/prefix
#   cmake --build build
#   NOISEBENCH_PLUGIN_PATH=build noisebench run matrix.json --out results
#
# Nothing here refers to the noisebench source tree: find_package gives the
# SDK target and noisebench_add_plugin, which sets C++20, hidden visibility
# and the install destination (lib/noisebench/plugins under this project's
# install prefix).
cmake_minimum_required(VERSION 3.25)
project(noisebench_example_plugin VERSION 1.0.0 LANGUAGES CXX)

find_package(noisebench 0.1 REQUIRED)

noisebench_add_plugin(noisebench_example SOURCES one_plus_one_es.cpp rotated_ellipsoid.cpp)
