# The 2005 paper's reproduction, reduced (scripts/reproduce-pugh2005 --quick),
# end to end: both matrices run and the report is complete.
add_test(NAME reproduce_pugh2005_quick
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/reproduce_quick.sh" "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(reproduce_pugh2005_quick PROPERTIES TIMEOUT 600)

# The ablation matrix validates, a reduced version runs, and its ranking and
# paper-vs-ours view are written (tests/examples/ablation_quick.sh).
add_test(NAME pugh2005_ablation_quick
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/ablation_quick.sh" "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(pugh2005_ablation_quick PROPERTIES TIMEOUT 600)

# examples/swarm-learning.json reduced, and its report script, end to end.
add_test(NAME swarm_learning_quick
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/swarm_learning_quick.sh" "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(swarm_learning_quick PROPERTIES TIMEOUT 300)
