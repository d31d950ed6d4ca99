include(GoogleTest)

# noisebench_add_test(<name> SOURCES <src>... [LIBRARIES <lib>...])
# One GoogleTest executable, its tests discovered by ctest. The tests know
# where the built plugins and the runner binary are through compile
# definitions, so that they exercise the real loader and the real command.
function(noisebench_add_test name)
  cmake_parse_arguments(NBT "" "" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
  add_executable(${name} ${NBT_SOURCES})
  target_link_libraries(${name} PRIVATE noisebench::core fmt::fmt GTest::gtest GTest::gtest_main ${NBT_LIBRARIES})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  target_compile_definitions(${name} PRIVATE
    NOISEBENCH_TEST_PLUGIN_DIR="${NOISEBENCH_PLUGIN_OUTPUT_DIRECTORY}"
    NOISEBENCH_TEST_FIXTURE_DIR="${CMAKE_BINARY_DIR}/tests/fixtures"
    NOISEBENCH_TEST_BINARY="$<TARGET_FILE:noisebench>"
    NOISEBENCH_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NOISEBENCH_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bin")
  # The tests load the plugins and call the runner: build those first.
  add_dependencies(${name} noisebench noisebench_all_plugins ${NBT_DEPENDS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(fixtures)
add_subdirectory(core)
add_subdirectory(runner)

# tests/plugins/<kind>/<name>/CMakeLists.txt and any other area folder.
file(GLOB_RECURSE _test_lists LIST_DIRECTORIES false "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
list(SORT _test_lists)
foreach(list_file IN LISTS _test_lists)
  get_filename_component(dir "${list_file}" DIRECTORY)
  file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${dir}")
  if(NOT rel MATCHES "^(core|runner|fixtures)(/|$)" AND NOT rel STREQUAL "support")
    add_subdirectory("${dir}")
  endif()
endforeach()
