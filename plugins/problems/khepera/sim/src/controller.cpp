#include <noisebench/khepera/controller.hpp>

#include "act.hpp"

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

// The network and the vehicle themselves are in act.hpp, where the
// simulator's step loops can inline them.
WheelCommand NeuralController::act(const SensorReadings& s) noexcept { return activate(s); }

BraitenbergController::BraitenbergController(const std::array<double, kSensorCount>& left,
                                             const std::array<double, kSensorCount>& right) noexcept
    : left_(left), right_(right), open_(respond(SensorReadings{})) {}

WheelCommand BraitenbergController::act(const SensorReadings& s) noexcept { return respond(s); }

}  // namespace noisebench::khepera
