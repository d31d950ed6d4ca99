# The noise models, through the real plugin loader and the real runner.
noisebench_add_test(noise_models_test
  SOURCES distributions_test.cpp coco_test.cpp contract_test.cpp stack_test.cpp end_to_end_test.cpp)
