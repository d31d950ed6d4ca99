noisebench_add_test(runner_test SOURCES run_test.cpp bad_input_test.cpp info_test.cpp)

# The runner at scale: threads, MPI, kill and resume, shards and merge, isolation.
noisebench_add_test(runner_scale_test SOURCES scale_test.cpp)
get_property(_runner_mpi GLOBAL PROPERTY NOISEBENCH_RUNNER_HAS_MPI)
if(_runner_mpi)
  target_compile_definitions(runner_scale_test PRIVATE NOISEBENCH_TEST_RUNNER_MPI=1)
endif()
noisebench_add_test(runner_bench_test SOURCES bench_test.cpp)
noisebench_add_test(runner_replay_test SOURCES replay_test.cpp)
noisebench_add_test(runner_evaluate_test SOURCES evaluate_test.cpp)
# The runner library's commands called in-process.
noisebench_add_test(runner_commands_test SOURCES commands_test.cpp LIBRARIES noisebench::runner)
