noisebench_add_test(khepera_test
  SOURCES simulator_test.cpp problem_test.cpp
  LIBRARIES noisebench_khepera_problem noisebench_khepera_sim)
