// The noise-models plugin library: one entry symbol for all its components.
// Formulas, parameters and references: docs/noise.md and each model's source.
#include "models.hpp"

NOISEBENCH_PLUGIN(plugin) {
  noisebench::noise_models::add_multiplicative(plugin);
  noisebench::noise_models::add_coco(plugin);
  noisebench::noise_models::add_student_t(plugin);
  noisebench::noise_models::add_outlier(plugin);
}
