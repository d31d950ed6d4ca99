noisebench_add_test(core_test SOURCES
  aggregation_test.cpp
  assessment_test.cpp
  evaluation_test.cpp
  loader_test.cpp
  matrix_test.cpp
  objective_ports_test.cpp
  params_test.cpp
  results_test.cpp
  rng_test.cpp
  suggest_test.cpp
  trace_test.cpp
  abi_guard_test.cpp)
target_compile_definitions(core_test PRIVATE NOISEBENCH_TEST_ABI_LOCK="${CMAKE_CURRENT_SOURCE_DIR}/abi.lock")
