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
/// That transform is the default (`roulette_transform: scaled`). Two others
/// that GA codes of the time used for minimisation are options:
///
///   inverse  w_i = 1 / (1 + |v_i - best|)     (the classic 1 / (1 + f), shifted
///                                               so that the best parent has 1
///                                               and negative values are allowed)
///   rank     w_i = P - rank_i                 (linear ranking: the best of P
///                                               parents gets P, the worst 1;
///                                               ties ranked by index)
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
#include <vector>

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

/// How believed values become roulette weights (the `roulette_transform` parameter).
enum class RouletteTransform { scaled, inverse, rank };

/// The `inverse` transform: w_i = 1 / (1 + |v_i - best|). Non-finite spreads
/// give every parent the weight 1.
inline void inverse_weights(const ConstValuesRef& values, Sense sense, ValuesRef weights) noexcept {
  const Eigen::Index n = values.size();
  double best = values[0];
  for (Eigen::Index i = 1; i < n; ++i) {
    if (better(sense, values[i], best)) best = values[i];
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double gap = std::abs(values[i] - best);
    weights[i] = std::isfinite(gap) ? 1.0 / (1.0 + gap) : 1.0;
  }
}

/// The `rank` transform: the parent of rank r (0 = best; ties to the lower
/// index) gets n - r. `order` must hold room for n indices. No allocation.
inline void rank_weights(const ConstValuesRef& values, Sense sense, std::vector<Eigen::Index>& order,
                         ValuesRef weights) {
  const Eigen::Index n = values.size();
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.begin() + n, [&](Eigen::Index i, Eigen::Index j) {
    if (values[i] != values[j]) return better(sense, values[i], values[j]);
    return i < j;
  });
  for (Eigen::Index r = 0; r < n; ++r) weights[order[static_cast<std::size_t>(r)]] = static_cast<double>(n - r);
}

/// A roulette wheel over at most `capacity` candidates; `set` prepares it for
/// one parent set, `spin` draws one index with probability w_i / sum w.
class RouletteWheel {
 public:
  /// Allocates room for `capacity` candidates (the population size).
  explicit RouletteWheel(Eigen::Index capacity) : cumulative_(capacity), order_(static_cast<std::size_t>(capacity)) {}

  /// Prepares the wheel for `values` (size <= capacity) with the default
  /// (`scaled`) transform. No allocation.
  void set(const ConstValuesRef& values, Sense sense, double epsilon) noexcept {
    set(values, sense, epsilon, RouletteTransform::scaled);
  }

  /// Prepares the wheel for `values` (size <= capacity) with `transform`
  /// (`epsilon` is used by `scaled` only). No allocation.
  void set(const ConstValuesRef& values, Sense sense, double epsilon, RouletteTransform transform) noexcept {
    n_ = values.size();
    auto w = cumulative_.head(n_);
    switch (transform) {
      case RouletteTransform::scaled:
        roulette_weights(values, sense, epsilon, w);
        break;
      case RouletteTransform::inverse:
        inverse_weights(values, sense, w);
        break;
      case RouletteTransform::rank:
        rank_weights(values, sense, order_, w);
        break;
    }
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
  std::vector<Eigen::Index> order_;  ///< the rank transform's scratch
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
