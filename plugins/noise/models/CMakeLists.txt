# The non-Gaussian noise models: multiplicative, COCO's three bbob-noisy
# models, Student-t and outliers. One library, several components.
noisebench_add_plugin(noisebench_noise_models
  SOURCES plugin.cpp multiplicative.cpp coco.cpp student_t.cpp outlier.cpp)
