# Two libraries:
#
#   noisebench::sdk   what a plugin author includes and links: the component
#                     interfaces (problem, noise, optimizer, objective), the
#                     plugin boundary and macro, schemas, aggregation, random
#                     streams, errors and the small vocabulary types. A shared
#                     library (libnoisebench.so) and the only installed headers.
#   noisebench::core  the host: the loader, the matrix, the results store, the
#                     budgeted objective, assessment and the execution of one
#                     run. Used by the runner, the reports, the tests and the
#                     benchmarks; a static library, never installed.
#
# Both keep their headers under include/noisebench/; each header belongs to
# exactly one of the two lists below.

set(NOISEBENCH_SDK_HEADERS
  include/noisebench/aggregation.hpp
  include/noisebench/error.hpp
  include/noisebench/initialisation.hpp
  include/noisebench/neighbourhood.hpp
  include/noisebench/noise.hpp
  include/noisebench/objective.hpp
  include/noisebench/optimizer.hpp
  include/noisebench/params.hpp
  include/noisebench/plugin.hpp
  include/noisebench/plugin/builder.hpp
  include/noisebench/plugin/entry.hpp
  include/noisebench/plugin/shims.hpp
  include/noisebench/plugin/toolchain.hpp
  include/noisebench/ports.hpp
  include/noisebench/problem.hpp
  include/noisebench/rng.hpp
  include/noisebench/suggest.hpp
  include/noisebench/types.hpp
  include/noisebench/version.hpp)

set(NOISEBENCH_HOST_HEADERS
  include/noisebench/assessment.hpp
  include/noisebench/evaluation.hpp
  include/noisebench/execute.hpp
  include/noisebench/loader.hpp
  include/noisebench/matrix.hpp
  include/noisebench/results.hpp)

# ---- the SDK ----
add_library(noisebench_sdk SHARED
  src/aggregation.cpp
  src/initialisation.cpp
  src/params.cpp
  src/suggest.cpp
  src/types.cpp)
add_library(noisebench::sdk ALIAS noisebench_sdk)
target_sources(noisebench_sdk PUBLIC
  FILE_SET sdk_headers TYPE HEADERS
  BASE_DIRS "${CMAKE_CURRENT_SOURCE_DIR}/include"
  FILES ${NOISEBENCH_SDK_HEADERS})
target_include_directories(noisebench_sdk PUBLIC
  $<BUILD_INTERFACE:${PCG_INCLUDE_DIR}>)
target_compile_features(noisebench_sdk PUBLIC cxx_std_20)
target_link_libraries(noisebench_sdk
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers
  PRIVATE fmt::fmt)
set_target_properties(noisebench_sdk PROPERTIES
  OUTPUT_NAME noisebench
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME sdk)

# ---- the host ----
add_library(noisebench_core STATIC
  src/assessment.cpp
  src/evaluation.cpp
  src/execute.cpp
  src/loader.cpp
  src/matrix.cpp
  src/results.cpp)
add_library(noisebench::core ALIAS noisebench_core)
target_sources(noisebench_core PUBLIC
  FILE_SET host_headers TYPE HEADERS
  BASE_DIRS "${CMAKE_CURRENT_SOURCE_DIR}/include"
  FILES ${NOISEBENCH_HOST_HEADERS})
target_link_libraries(noisebench_core
  PUBLIC noisebench::sdk
  PRIVATE fmt::fmt Boost::filesystem ${CMAKE_DL_LIBS} Threads::Threads)
# Where the bundled plugins are from the runner's own folder: the same in
# the build tree (which mirrors the install layout) and under the install
# prefix, for any CMAKE_INSTALL_BINDIR and CMAKE_INSTALL_LIBDIR (lib, lib64,
# lib/x86_64-linux-gnu).
file(RELATIVE_PATH NOISEBENCH_PLUGINS_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
  "${CMAKE_INSTALL_FULL_LIBDIR}/noisebench/plugins")
set_property(SOURCE src/loader.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "NOISEBENCH_PLUGINS_FROM_BINDIR=\"${NOISEBENCH_PLUGINS_FROM_BINDIR}\"")

# Installed SDK: the library (with its SONAME links), the SDK headers and the
# target exported as noisebench::sdk (the package files are written by
# cmake/Install.cmake). The host library and its headers are not installed.
install(TARGETS noisebench_sdk EXPORT noisebenchTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
  FILE_SET sdk_headers DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
