#include <noisebench/khepera/controller.hpp>

#include <algorithm>
#include <cmath>

namespace noisebench::khepera {

namespace {

// exp(-a) overflows to +inf for a < -709, which gives exactly 0: the logistic
// stays well defined for the unbounded weights the optimizers may produce.
// From a = 37 on, exp(-a) < 2^-53 and 1 + exp(-a) rounds to 1: the result is
// exactly 1 without the call (the large weights of the initialisation box
// saturate the neurons often).
inline double sigmoid(double a) noexcept {
  if (a >= 37.0) return 1.0;
  return 1.0 / (1.0 + std::exp(-a));
}

}  // namespace

void NeuralController::set_weights(const double* weights) noexcept {
  std::copy(weights, weights + kWeightCount, weights_.begin());
}

WheelCommand NeuralController::act(const SensorReadings& s) noexcept {
  const double* wl = weights_.data();
  const double* wr = weights_.data() + kPerNeuron;
  // The sums as balanced trees: a step's sensing, control and motion form
  // one chain of dependent operations, and a tree of additions is a third as
  // long as a running sum.
  const auto activation = [&s](const double* w, double self, double lateral) {
    const double s01 = w[0] * s[0] + w[1] * s[1], s23 = w[2] * s[2] + w[3] * s[3];
    const double s45 = w[4] * s[4] + w[5] * s[5], s67 = w[6] * s[6] + w[7] * s[7];
    const double rest = w[kBias] + (w[kSelf] * self + w[kLateral] * lateral);
    return ((s01 + s23) + (s45 + s67)) + rest;
  };
  static_assert(kSensorCount == 8, "activation() sums eight sensor terms");
  const double a_left = activation(wl, y_left_, y_right_);
  const double a_right = activation(wr, y_right_, y_left_);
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
