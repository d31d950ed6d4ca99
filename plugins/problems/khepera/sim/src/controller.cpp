#include <noisebench/khepera/controller.hpp>

#include <algorithm>
#include <cmath>

namespace noisebench::khepera {

namespace {

// exp(-a) overflows to +inf for a < -709, which gives exactly 0: the logistic
// stays well defined for the unbounded weights the optimizers may produce.
inline double sigmoid(double a) noexcept { return 1.0 / (1.0 + std::exp(-a)); }

}  // namespace

void NeuralController::set_weights(const double* weights) noexcept {
  std::copy(weights, weights + kWeightCount, weights_.begin());
}

WheelCommand NeuralController::act(const SensorReadings& s) noexcept {
  const double* wl = weights_.data();
  const double* wr = weights_.data() + kPerNeuron;
  double a_left = wl[kBias] + wl[kSelf] * y_left_ + wl[kLateral] * y_right_;
  double a_right = wr[kBias] + wr[kSelf] * y_right_ + wr[kLateral] * y_left_;
  for (std::size_t j = 0; j < kSensorCount; ++j) {
    a_left += wl[j] * s[j];
    a_right += wr[j] * s[j];
  }
  y_left_ = sigmoid(a_left);
  y_right_ = sigmoid(a_right);
  return {2.0 * y_left_ - 1.0, 2.0 * y_right_ - 1.0};
}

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
