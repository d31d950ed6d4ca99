# The NLopt baselines. NLopt (Debian: libnlopt-cxx-dev) installs two CMake
# packages under the same name: NLopt::nlopt_cxx (with the C++ algorithms,
# e.g. GN_AGS) and NLopt::nlopt (C only). Either works: the plugin reads the
# list of algorithms from the library it is linked against.
include("${CMAKE_CURRENT_LIST_DIR}/FindNloptTarget.cmake")
if(NOT NOISEBENCH_NLOPT_TARGET)
  message(STATUS "nlopt plugin: NLopt not found, skipped (install libnlopt-cxx-dev)")
  return()
endif()

noisebench_add_plugin(noisebench_nlopt
  SOURCES plugin.cpp nlopt_optimizer.cpp algorithms.cpp
  LIBRARIES ${NOISEBENCH_NLOPT_TARGET})
target_include_directories(noisebench_nlopt PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
