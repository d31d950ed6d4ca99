# noisebench_add_plugin(<target> SOURCES <src>... [LIBRARIES <lib>...] [NO_INSTALL])
#
# Builds a noisebench plugin: a MODULE library linked against noisebench::sdk,
# compiled as C++20 with hidden visibility so that only the entry symbol
# written by NOISEBENCH_PLUGIN is exported. Used in-tree and, through the
# installed package (find_package(noisebench)), by third-party plugin projects.
#
# Unless NO_INSTALL is given, `cmake --install` puts the library in
# <prefix>/lib/noisebench/plugins: for a third-party project that is its own
# install prefix. The runner finds it there when the prefix is noisebench's,
# and otherwise through NOISEBENCH_PLUGIN_PATH or --plugin-dir.
#
# Example (a third-party CMakeLists.txt):
#   find_package(noisebench 0.1 REQUIRED)
#   noisebench_add_plugin(my_plugin SOURCES my_plugin.cpp LIBRARIES some::dependency)
include_guard(GLOBAL)
include(GNUInstallDirs)

function(noisebench_add_plugin target)
  cmake_parse_arguments(NBP "NO_INSTALL" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT NBP_SOURCES)
    message(FATAL_ERROR "noisebench_add_plugin(${target}): SOURCES is required")
  endif()
  if(NOT TARGET noisebench::sdk)
    message(FATAL_ERROR "noisebench_add_plugin(${target}): noisebench::sdk is not defined; "
                        "call find_package(noisebench REQUIRED) first")
  endif()
  add_library(${target} MODULE ${NBP_SOURCES})
  target_link_libraries(${target} PRIVATE noisebench::sdk ${NBP_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES
    CXX_EXTENSIONS OFF
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON)
  if(DEFINED NOISEBENCH_PLUGIN_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY "${NOISEBENCH_PLUGIN_OUTPUT_DIRECTORY}")
  endif()
  if(TARGET noisebench_all_plugins)
    add_dependencies(noisebench_all_plugins ${target})
  endif()
  if(NBP_NO_INSTALL)
    return()
  endif()
  # In-tree the top level defines the plugin folder; from the installed
  # package it is the same relative folder under the caller's prefix.
  if(DEFINED NOISEBENCH_PLUGIN_SUBDIR)
    set(subdir "${NOISEBENCH_PLUGIN_SUBDIR}")
  else()
    set(subdir "${CMAKE_INSTALL_LIBDIR}/noisebench/plugins")
  endif()
  # Installed plugins find the core library two levels up (lib/noisebench/plugins
  # -> lib); a third-party plugin installed under another prefix also looks in
  # the SDK's own library folder.
  set(rpath "$ORIGIN/../..")
  if(DEFINED noisebench_LIBRARY_DIR)
    list(APPEND rpath "${noisebench_LIBRARY_DIR}")
  endif()
  set_target_properties(${target} PROPERTIES INSTALL_RPATH "${rpath}")
  install(TARGETS ${target} LIBRARY DESTINATION "${subdir}")
endfunction()
