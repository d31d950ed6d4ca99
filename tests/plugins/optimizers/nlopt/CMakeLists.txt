# The nlopt plugin, through the real loader; the tests link NLopt themselves
# to compare the plugin with a direct nlopt::opt call.
include("${PROJECT_SOURCE_DIR}/plugins/optimizers/nlopt/FindNloptTarget.cmake")
if(NOT NOISEBENCH_NLOPT_TARGET)
  message(STATUS "nlopt tests: NLopt not found, skipped")
  return()
endif()
noisebench_add_test(nlopt_test
  SOURCES params_test.cpp run_test.cpp reference_test.cpp determinism_test.cpp
  LIBRARIES ${NOISEBENCH_NLOPT_TARGET} GTest::gmock Threads::Threads)
