# The installed package: `cmake --install <build> --prefix <prefix>` gives
#
#   bin/noisebench                         the runner (finds the plugins below)
#   lib/libnoisebench.so.*                 the SDK library
#   lib/noisebench/plugins/*.so            the bundled plugins
#   (lib is CMAKE_INSTALL_LIBDIR: lib64 or lib/<multiarch> on some systems)
#   include/noisebench/*.hpp, plugin/*.hpp the SDK headers (core/CMakeLists.txt lists
#                                          them; the host's headers are not installed)
#   lib/cmake/noisebench/                  find_package(noisebench): noisebench::sdk
#                                          and noisebench_add_plugin()
#   share/doc/noisebench/writing-plugins.md
#
# The SDK library, the runner and the plugins carry their own install()
# rules; this file writes the CMake package around the exported SDK target.
include_guard(GLOBAL)
include(CMakePackageConfigHelpers)

set(NOISEBENCH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/noisebench")

install(EXPORT noisebenchTargets
  NAMESPACE noisebench::
  FILE noisebenchTargets.cmake
  DESTINATION "${NOISEBENCH_INSTALL_CMAKEDIR}")

configure_package_config_file(
  "${CMAKE_CURRENT_LIST_DIR}/noisebenchConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/cmake/noisebenchConfig.cmake"
  INSTALL_DESTINATION "${NOISEBENCH_INSTALL_CMAKEDIR}"
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_BINDIR NOISEBENCH_PLUGIN_SUBDIR)

# A plugin must be built with the same ABI as the host; the ABI changes only
# with the minor version while noisebench is 0.x, so only that much is promised.
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/cmake/noisebenchConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)

install(FILES
  "${CMAKE_BINARY_DIR}/cmake/noisebenchConfig.cmake"
  "${CMAKE_BINARY_DIR}/cmake/noisebenchConfigVersion.cmake"
  "${CMAKE_CURRENT_LIST_DIR}/NoisebenchPlugin.cmake"
  DESTINATION "${NOISEBENCH_INSTALL_CMAKEDIR}")

install(FILES "${PROJECT_SOURCE_DIR}/docs/writing-plugins.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
