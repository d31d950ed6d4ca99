# The plugin SDK: the conformance checker (in-process over every bundled
# plugin, the broken fixtures and a library of misbehaving components, and
# as the `check-plugin` command), and an outside CMake project built against
# the installed package.

# Not a bundled plugin: built next to the tests, never installed.
noisebench_add_plugin(sdk_misbehaving SOURCES misbehaving_plugin.cpp NO_INSTALL)
set_target_properties(sdk_misbehaving PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/fixtures"
  OUTPUT_NAME misbehaving)

# The checker is the runner library's (runner/src/commands/check_plugin.hpp).
noisebench_add_test(sdk_test
  SOURCES conformance_test.cpp check_plugin_command_test.cpp
  LIBRARIES noisebench::runner fmt::fmt
  DEPENDS sdk_misbehaving)
target_compile_definitions(sdk_test PRIVATE NOISEBENCH_TEST_MISBEHAVING="$<TARGET_FILE:sdk_misbehaving>")

# Installs the whole build into a temporary prefix, builds
# examples/third_party_plugin against it and runs its matrix with the
# installed runner. Meaningful only after a full build (scripts/build).
add_test(NAME sdk_out_of_tree
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.sh" "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
set_tests_properties(sdk_out_of_tree PROPERTIES
  ENVIRONMENT "NOISEBENCH_CMAKE=${CMAKE_COMMAND};NOISEBENCH_CMAKE_GENERATOR=${CMAKE_GENERATOR}"
  TIMEOUT 900)
