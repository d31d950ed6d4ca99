# The pagmo2 baselines (Debian: libpagmo-dev). Skipped when pagmo2 is not found.
find_package(pagmo CONFIG QUIET)
if(NOT pagmo_FOUND)
  message(STATUS "pagmo plugin: pagmo2 not found, skipped (install libpagmo-dev)")
  return()
endif()

# oneTBB, which pagmo2 itself links: pagmo2's batch evaluator checks its
# input and output in a TBB parallel loop, and the plugin keeps that loop on
# the calling thread (pagmo_optimizer.cpp, SerialTbb).
find_package(TBB CONFIG QUIET)
if(NOT TBB_FOUND)
  message(STATUS "pagmo plugin: oneTBB's CMake package not found, skipped (install libtbb-dev)")
  return()
endif()

noisebench_add_plugin(noisebench_pagmo
  SOURCES plugin.cpp pagmo_optimizer.cpp algorithms.cpp
  LIBRARIES Pagmo::pagmo TBB::tbb)
target_include_directories(noisebench_pagmo PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
