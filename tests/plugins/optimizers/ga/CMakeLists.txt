noisebench_add_test(ga_test SOURCES ga_operators_test.cpp ga_params_test.cpp ga_run_test.cpp)
# The plugin's selection and operator headers are tested directly.
target_include_directories(ga_test PRIVATE "${PROJECT_SOURCE_DIR}/plugins/optimizers/ga")

# Counts allocations by interposing malloc, so it gets a process of its own.
noisebench_add_test(ga_alloc_test SOURCES ga_alloc_test.cpp)
