noisebench_add_test(pso_test SOURCES
  params_test.cpp
  topology_test.cpp
  reevaluation_test.cpp
  budget_test.cpp
  quality_test.cpp
  ocba_test.cpp
  resampling_test.cpp
  variants_test.cpp
  proximity_test.cpp)
# topology.hpp and ocba.hpp are header-only and pure: the tests check their
# index sets and allocations directly.
target_include_directories(pso_test PRIVATE "${PROJECT_SOURCE_DIR}/plugins/optimizers/pso")
