# The repository's scripts that other checks rely on.
add_test(NAME compare_runs_script
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/compare_runs_test.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(compare_runs_script PROPERTIES TIMEOUT 60)
add_test(NAME compare_engines_script
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/compare_engines_test.sh" "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}")
set_tests_properties(compare_engines_script PROPERTIES TIMEOUT 120)
