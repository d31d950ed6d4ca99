/// @file selection.hpp
/// Parent selection of the GA family: the roulette wheel and tournaments.
///
/// Used by the `ga` / `ga_min` optimizer (ga.cpp) once per child; included by
/// its tests to check the selection frequencies directly. Header-only and
/// allocation-free once constructed.
///
/// The roulette wheel of Holland's GA (fitness-proportionate selection, as in
/// Pugh, Zhang & Martinoli, IEEE SIS 2005) needs positive weights that grow
/// with quality. Noisebench problems may minimise and may take negative
/// values, so the believed values v_i of the parent set are transformed first:
///
///   worst  = the worst v_i under the problem's sense (largest when minimising)
///   spread = |best - worst|
///   w_i    = |v_i - worst| / spread + epsilon        (spread > 0)
///   w_i    = 1                                       (spread = 0 or not finite)
///
/// For minimisation |v_i - worst| = worst - v_i, for maximisation v_i - worst,
/// so the weights order the parents by quality whatever the sign of the
/// values. Dividing by the spread makes selection invariant to shifting and
/// scaling the objective; `epsilon` (default 0.01) keeps the worst parent
/// selectable: it is picked (1 + epsilon) / epsilon = 101 times less often
/// than the best.
///
/// Example:
///   noisebench::ga::RouletteWheel wheel(20);
///   wheel.set(believed, noisebench::Sense::minimize, 0.01);
///   Eigen::Index parent = wheel.spin(rng);
#pragma once

#include <noisebench/rng.hpp>
#include <noisebench/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace noisebench::ga {

/// Default roulette epsilon (the worst parent's weight, in units of the spread).
inline constexpr double kDefaultRouletteEpsilon = 0.01;

/// Writes the roulette weight of each of `values` into `weights` (same size),
/// by the transform in the file comment. Never fails; `values` must be
/// non-empty.
inline void roulette_weights(const ConstValuesRef& values, Sense sense, double epsilon, ValuesRef weights) noexcept {
  const Eigen::Index n = values.size();
  double worst = values[0];
  double best = values[0];
  for (Eigen::Index i = 1; i < n; ++i) {
    if (better(sense, worst, values[i])) worst = values[i];
    if (better(sense, values[i], best)) best = values[i];
  }
  const double spread = std::abs(best - worst);
  if (!(spread > 0.0) || !std::isfinite(spread)) {
    weights.setOnes();  // all parents equal (or beyond double range): uniform choice
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) weights[i] = std::abs(values[i] - worst) / spread + epsilon;
}

/// A roulette wheel over at most `capacity` candidates; `set` prepares it for
/// one parent set, `spin` draws one index with probability w_i / sum w.
class RouletteWheel {
 public:
  /// Allocates room for `capacity` candidates (the population size).
  explicit RouletteWheel(Eigen::Index capacity) : cumulative_(capacity) {}

  /// Prepares the wheel for `values` (size <= capacity). No allocation.
  void set(const ConstValuesRef& values, Sense sense, double epsilon) noexcept {
    n_ = values.size();
    auto w = cumulative_.head(n_);
    roulette_weights(values, sense, epsilon, w);
    for (Eigen::Index i = 1; i < n_; ++i) w[i] += w[i - 1];
  }

  /// Draws one index in [0, size()) (one uniform deviate from `rng`).
  Eigen::Index spin(Rng& rng) const noexcept {
    const double* first = cumulative_.data();
    const double u = rng.uniform() * first[n_ - 1];
    const double* hit = std::upper_bound(first, first + n_, u);
    // u < total always, but guard the last slot against rounding.
    return std::min<Eigen::Index>(hit - first, n_ - 1);
  }

  /// The probability that `spin` returns i.
  double probability(Eigen::Index i) const noexcept {
    const double lo = i == 0 ? 0.0 : cumulative_[i - 1];
    return (cumulative_[i] - lo) / cumulative_[n_ - 1];
  }

  Eigen::Index size() const noexcept { return n_; }

 private:
  Eigen::VectorXd cumulative_;
  Eigen::Index n_ = 0;
};

/// Tournament selection: draws `size` candidates uniformly with replacement
/// and returns the one with the best value (the first drawn on ties).
inline Eigen::Index tournament(const ConstValuesRef& values, Sense sense, int size, Rng& rng) noexcept {
  const auto n = static_cast<std::uint64_t>(values.size());
  auto winner = static_cast<Eigen::Index>(rng.below(n));
  for (int k = 1; k < size; ++k) {
    const auto c = static_cast<Eigen::Index>(rng.below(n));
    if (better(sense, values[c], values[winner])) winner = c;
  }
  return winner;
}

}  // namespace noisebench::ga
