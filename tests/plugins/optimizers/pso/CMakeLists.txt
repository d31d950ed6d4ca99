noisebench_add_test(pso_test SOURCES
  params_test.cpp
  topology_test.cpp
  reevaluation_test.cpp
  budget_test.cpp
  quality_test.cpp)
# topology.hpp is header-only and pure: the tests check its index sets directly.
target_include_directories(pso_test PRIVATE "${PROJECT_SOURCE_DIR}/plugins/optimizers/pso")
