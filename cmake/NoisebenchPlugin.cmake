# noisebench_add_plugin(<target> SOURCES <src>... [LIBRARIES <lib>...] [NO_INSTALL])
#
# Builds a noisebench plugin: a MODULE library linked against noisebench::sdk,
# compiled as C++20 with hidden visibility so that only the entry symbol
# written by NOISEBENCH_PLUGIN is exported. Used in-tree and, through the
# installed package, by third-party plugin projects.
include_guard(GLOBAL)

function(noisebench_add_plugin target)
  cmake_parse_arguments(NBP "NO_INSTALL" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT NBP_SOURCES)
    message(FATAL_ERROR "noisebench_add_plugin(${target}): SOURCES is required")
  endif()
  add_library(${target} MODULE ${NBP_SOURCES})
  target_link_libraries(${target} PRIVATE noisebench::sdk ${NBP_LIBRARIES})
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES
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
  if(DEFINED NOISEBENCH_PLUGIN_SUBDIR AND NOT NBP_NO_INSTALL)
    # Installed plugins find the core library two levels up (lib/noisebench/plugins -> lib).
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION "${NOISEBENCH_PLUGIN_SUBDIR}")
  endif()
endfunction()
