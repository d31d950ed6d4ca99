noisebench_add_test(khepera_test
  SOURCES simulator_test.cpp problem_test.cpp motor_test.cpp learning_test.cpp swarm_test.cpp lanes_test.cpp
  LIBRARIES noisebench_khepera_problem noisebench_khepera_sim noisebench_khepera_previous)

# Counts allocations by interposing malloc, so it gets a process of its own.
noisebench_add_test(khepera_alloc_test SOURCES alloc_test.cpp LIBRARIES noisebench_khepera_problem noisebench_khepera_sim)
