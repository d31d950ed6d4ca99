#include <noisebench/khepera/controller.hpp>

#include "neural.hpp"

#include <algorithm>
#include <cmath>

namespace noisebench::khepera {

void NeuralController::set_weights(const double* weights) noexcept {
  std::copy(weights, weights + kWeightCount, weights_.begin());
  for (std::size_t k = 0; k < kPerNeuron; ++k) {
    pairs_[2 * k] = weights[k];
    pairs_[2 * k + 1] = weights[kPerNeuron + k];
  }
  sensors_finite_ = true;
  for (std::size_t j = 0; j < kSensorCount; ++j) {
    sensors_finite_ = sensors_finite_ && std::isfinite(weights[j]) && std::isfinite(weights[kPerNeuron + j]);
  }
}

// The network itself is in neural.hpp, where the simulator's step loop can
// inline it.
WheelCommand NeuralController::act(const SensorReadings& s) noexcept { return activate(s); }

WheelCommand BraitenbergController::act(const SensorReadings& s) noexcept {
  double left = 0.0, right = 0.0;
  for (std::size_t j = 0; j < kSensorCount; ++j) {
    const double x = 1.0 - 2.0 * s[j];
    left += left_[j] * x;
    right += right_[j] * x;
  }
  return {std::clamp(left, -1.0, 1.0), std::clamp(right, -1.0, 1.0)};
}

}  // namespace noisebench::khepera
