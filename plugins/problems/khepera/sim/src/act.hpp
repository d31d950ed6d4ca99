// The arithmetic of the neural controller and the Braitenberg vehicle
// (controller.hpp), inline: their virtual act() calls it, and so do the
// simulator's step loops (simulator.cpp), where it joins the step's chain of
// dependent operations without a call. Private to the simulator library.
#pragma once

#include <noisebench/khepera/controller.hpp>

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace noisebench::khepera {

namespace neural_detail {

// exp(-a) overflows to +inf for a < -709, which gives exactly 0: the logistic
// stays well defined for the unbounded weights the optimizers may produce.
// From a = 37 on, exp(-a) < 2^-53 and 1 + exp(-a) rounds to 1: the result is
// exactly 1 without the call (the large weights of the initialisation box
// saturate the neurons often).
inline double sigmoid(double a) noexcept {
  if (a >= 37.0) return 1.0;
  return 1.0 / (1.0 + std::exp(-a));
}

}  // namespace neural_detail

template <bool kBlind>
inline WheelCommand NeuralController::activate_as(const SensorReadings& s) noexcept {
  // The sums as balanced trees: a step's sensing, control and motion form
  // one chain of dependent operations, and a tree of additions is a third as
  // long as a running sum.
  //
  // kBlind: every reading is 0 and the sensor weights are finite, so each
  // sensor term w * 0 is +-0 and their sum +-0; added to `rest` it gives
  // `rest`, or +-0 when `rest` is +-0, where the logistic is 0.5 either way.
  // The sensor terms are then left out: the same outputs, a shorter chain.
  static_assert(kSensorCount == 8, "act() sums eight sensor terms");
  double a_left, a_right;
#if defined(__SSE2__)
  // Both neurons at once, the left one in the low lane: the same operations
  // in the same order on each lane as the scalar code below, so the same values.
  const double* w = pairs_.data();
  const __m128d self = _mm_set_pd(y_right_, y_left_), lateral = _mm_set_pd(y_left_, y_right_);
  const __m128d rest = _mm_add_pd(
      _mm_load_pd(w + 2 * kBias),
      _mm_add_pd(_mm_mul_pd(_mm_load_pd(w + 2 * kSelf), self), _mm_mul_pd(_mm_load_pd(w + 2 * kLateral), lateral)));
  __m128d a = rest;
  if constexpr (!kBlind) {
    const auto term = [w, &s](std::size_t j) { return _mm_mul_pd(_mm_load_pd(w + 2 * j), _mm_set1_pd(s[j])); };
    const __m128d s01 = _mm_add_pd(term(0), term(1)), s23 = _mm_add_pd(term(2), term(3));
    const __m128d s45 = _mm_add_pd(term(4), term(5)), s67 = _mm_add_pd(term(6), term(7));
    a = _mm_add_pd(_mm_add_pd(_mm_add_pd(s01, s23), _mm_add_pd(s45, s67)), rest);
  }
  a_left = _mm_cvtsd_f64(a);
  a_right = _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
#else
  const double* wl = weights_.data();
  const double* wr = weights_.data() + kPerNeuron;
  const auto activation = [&s](const double* w, double self, double lateral) {
    const double rest = w[kBias] + (w[kSelf] * self + w[kLateral] * lateral);
    if constexpr (kBlind) return rest;
    const double s01 = w[0] * s[0] + w[1] * s[1], s23 = w[2] * s[2] + w[3] * s[3];
    const double s45 = w[4] * s[4] + w[5] * s[5], s67 = w[6] * s[6] + w[7] * s[7];
    return ((s01 + s23) + (s45 + s67)) + rest;
  };
  a_left = activation(wl, y_left_, y_right_);
  a_right = activation(wr, y_right_, y_left_);
#endif
  y_left_ = neural_detail::sigmoid(a_left);
  y_right_ = neural_detail::sigmoid(a_right);
  return {2.0 * y_left_ - 1.0, 2.0 * y_right_ - 1.0};
}

inline WheelCommand NeuralController::activate(const SensorReadings& s) noexcept { return activate_as<false>(s); }

inline WheelCommand NeuralController::activate_blind(const SensorReadings& zeros) noexcept {
  return sensors_finite_ ? activate_as<true>(zeros) : activate_as<false>(zeros);
}

inline WheelCommand BraitenbergController::respond(const SensorReadings& s) const noexcept {
  double left = 0.0, right = 0.0;
  for (std::size_t j = 0; j < kSensorCount; ++j) {
    const double x = 1.0 - 2.0 * s[j];
    left += left_[j] * x;
    right += right_[j] * x;
  }
  return {std::clamp(left, -1.0, 1.0), std::clamp(right, -1.0, 1.0)};
}

}  // namespace noisebench::khepera
