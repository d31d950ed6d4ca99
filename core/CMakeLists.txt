# The SDK: headers for plugin authors and the host library (loader, matrix,
# objective, assessment, results). Plugins and the runner link it.
add_library(noisebench_core SHARED
  src/aggregation.cpp
  src/assessment.cpp
  src/evaluation.cpp
  src/execute.cpp
  src/loader.cpp
  src/matrix.cpp
  src/params.cpp
  src/results.cpp
  src/suggest.cpp
  src/types.cpp)
add_library(noisebench::core ALIAS noisebench_core)
add_library(noisebench::sdk ALIAS noisebench_core)
target_include_directories(noisebench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PCG_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(noisebench_core PUBLIC cxx_std_20)
target_link_libraries(noisebench_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers
  PRIVATE fmt::fmt Boost::filesystem ${CMAKE_DL_LIBS} Threads::Threads)
set_target_properties(noisebench_core PROPERTIES
  OUTPUT_NAME noisebench
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME sdk)

# Installed SDK: the library (with its SONAME links), the plugin author's
# headers, and the target exported as noisebench::sdk (the package files are
# written by cmake/Install.cmake).
install(TARGETS noisebench_core EXPORT noisebenchTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY include/noisebench DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" FILES_MATCHING PATTERN "*.hpp")
