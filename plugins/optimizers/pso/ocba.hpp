/// @file ocba.hpp
/// Optimal Computing Budget Allocation (OCBA) for selecting the best of k
/// candidates from noisy samples: how to spend `delta` more samples.
///
/// Chen, C.-H., Lin, J., Yücesan, E. & Chick, S. E. (2000). "Simulation budget
/// allocation for further enhancing the efficiency of ordinal optimization."
/// Discrete Event Dynamic Systems 10, 251-270; the sequential procedure as
/// given in Chen, C.-H. & Lee, L. H. (2010), "Stochastic Simulation
/// Optimization: An Optimal Computing Budget Allocation", World Scientific.
/// pso_ocba (pso_ocba.hpp) calls it once per increment.
///
/// With sample means m_i, sample variances s_i^2, counts n_i, b the
/// candidate with the best mean and d_i = |m_i - m_b| its gap to the best,
/// the asymptotically optimal shares N_i of a total T satisfy
///
///   N_i / N_j = (s_i / d_i)^2 / (s_j / d_j)^2        for i, j != b,
///   N_b       = s_b * sqrt( sum_{i != b} N_i^2 / s_i^2 ).
///
/// So the weights are w_i = s_i^2 / d_i^2 (i != b) and
/// w_b = s_b * sqrt( sum_{i != b} w_i^2 / s_i^2 ) = s_b * sqrt( sum s_i^2 / d_i^4 ),
/// the second form being defined (0) for a candidate with zero variance.
/// The procedure (Chen & Lee 2010): T = sum n_i + delta; every
/// candidate wants floor(T_a w_i / W_a) samples, where W_a sums the weights
/// of the candidates still active and T_a is T minus what the inactive ones
/// hold; a candidate that already holds more than it wants keeps what it has
/// and leaves the active set; repeat until none leaves. Each candidate then
/// receives its wanted count minus what it holds, and what rounding leaves of
/// T goes to the best. The extras always sum to exactly delta.
///
/// Limits of the formula, decided here (docs/pso.md, "Choices where the
/// papers are silent"):
///   - a candidate with zero variance (below `variance_floor`, see pso_ocba)
///     has weight 0: it is known exactly and gets nothing;
///   - when every weight is 0 (a noise-free problem) nothing is allocated and
///     allocate() returns 0;
///   - a non-best candidate with positive variance tied with the best's mean
///     (d_i = 0, infinite weight) shares the increment equally with the other
///     tied ones and the best (when its variance is positive);
///   - the rounding remainder goes to the best, or to the candidate of largest
///     weight when the best has weight 0; ties between equal means or weights
///     go to the lowest index.
///
/// Pure and header-only so that tests can check allocations directly.
///
/// Example (the worked example of Chen & Lee 2010):
///   noisebench::pso::Ocba ocba(5);
///   std::vector<double> m{1.2, 2.1, 3.4, 4.87, 6.05}, v{3.3, 2.0, 4.5, 5.3, 6.9};
///   std::vector<std::int64_t> n{12, 6, 5, 5, 4}, extra(5);
///   ocba.allocate(m, v, n, 100, noisebench::Sense::minimize, extra);  // extra = {48, 38, 11, 2, 1}
#pragma once

#include <noisebench/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace noisebench::pso {

/// OCBA's allocation with scratch space for up to `capacity` candidates, so
/// that calls inside an optimizer's loop do not allocate.
class Ocba {
 public:
  explicit Ocba(std::size_t capacity = 0) { reserve(capacity); }

  void reserve(std::size_t capacity) {
    weight_.resize(std::max(weight_.size(), capacity));
    wanted_.resize(std::max(wanted_.size(), capacity));
    active_.resize(std::max(active_.size(), capacity));
  }

  /// The OCBA weights of the candidates (see the file comment) into
  /// `weight`; returns the index of the best mean. Infinite weights mark a
  /// tie with the best (see allocate). Requires at least one candidate.
  static std::size_t weights(std::span<const double> mean, std::span<const double> variance, Sense sense,
                             std::span<double> weight) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const std::size_t k = mean.size();
    std::size_t b = 0;
    for (std::size_t i = 1; i < k; ++i) {
      if (noisebench::better(sense, mean[i], mean[b])) b = i;
    }
    double sum = 0.0;  // sum over i != b of s_i^2 / d_i^4
    bool tied = false;
    for (std::size_t i = 0; i < k; ++i) {
      weight[i] = 0.0;
      if (i == b || !(variance[i] > 0.0)) continue;
      const double gap = std::abs(mean[i] - mean[b]);
      if (gap == 0.0) {
        weight[i] = kInf;
        tied = true;
        continue;
      }
      const double g2 = gap * gap;
      weight[i] = variance[i] / g2;
      sum += variance[i] / (g2 * g2);
    }
    if (tied) {
      weight[b] = variance[b] > 0.0 ? kInf : 0.0;
    } else {
      weight[b] = std::sqrt(variance[b] * sum);
    }
    return b;
  }

  /// Distributes `delta` more samples over the candidates (means, variances,
  /// samples held so far) into `extra`; returns how many it allocated:
  /// `delta`, or 0 when every weight is 0 (then `extra` is all 0).
  std::int64_t allocate(std::span<const double> mean, std::span<const double> variance,
                        std::span<const std::int64_t> count, std::int64_t delta, Sense sense,
                        std::span<std::int64_t> extra) {
    const std::size_t k = mean.size();
    std::fill(extra.begin(), extra.end(), 0);
    if (k == 0 || delta <= 0) return 0;
    reserve(k);
    const std::span<double> w(weight_.data(), k);
    const std::size_t b = weights(mean, variance, sense, w);

    if (std::isinf(*std::max_element(w.begin(), w.end()))) {
      share_among_ties(w, b, delta, extra);
      return delta;
    }
    return proportional(w, b, count, delta, extra);
  }

 private:
  /// Ties with the best: equal shares among the tied ones; the remainder one
  /// each, the best first, then the others in index order.
  static void share_among_ties(std::span<const double> w, std::size_t b, std::int64_t delta,
                               std::span<std::int64_t> extra) {
    const std::size_t k = w.size();
    std::int64_t tied = 0;
    for (std::size_t i = 0; i < k; ++i) tied += std::isinf(w[i]) ? 1 : 0;
    std::int64_t left = delta;
    for (std::size_t i = 0; i < k; ++i) {
      if (!std::isinf(w[i])) continue;
      extra[i] = delta / tied;
      left -= extra[i];
    }
    if (left > 0 && std::isinf(w[b])) {
      ++extra[b];
      --left;
    }
    for (std::size_t i = 0; i < k && left > 0; ++i) {
      if (i == b || !std::isinf(w[i])) continue;
      ++extra[i];
      --left;
    }
  }

  /// No ties: the samples held plus delta shared in proportion to the
  /// weights, no candidate below what it holds (those are fixed at their
  /// count and the rest shared again); the rounding remainder goes to the
  /// best (or the heaviest). Returns delta, or 0 when every weight is 0.
  std::int64_t proportional(std::span<const double> w, std::size_t b, std::span<const std::int64_t> count,
                            std::int64_t delta, std::span<std::int64_t> extra) {
    const std::size_t k = w.size();
    double total_weight = 0.0;
    std::size_t heaviest = 0;
    for (std::size_t i = 0; i < k; ++i) {
      total_weight += w[i];
      if (w[i] > w[heaviest]) heaviest = i;
    }
    if (!(total_weight > 0.0)) return 0;

    std::int64_t held = 0;
    for (std::size_t i = 0; i < k; ++i) held += count[i];
    const std::int64_t total = held + delta;
    for (std::size_t i = 0; i < k; ++i) {
      active_[i] = 1;
      wanted_[i] = 0;
    }
    while (share(w, count, total)) {
    }
    std::int64_t given = 0;
    for (std::size_t i = 0; i < k; ++i) {
      extra[i] = wanted_[i] - count[i];
      given += extra[i];
    }
    extra[w[b] > 0.0 ? b : heaviest] += delta - given;
    return delta;
  }

  /// One round of the proportional share of `total` among the active
  /// candidates; fixes those it would give less than they hold. Returns true
  /// when it fixed any (another round is needed).
  bool share(std::span<const double> w, std::span<const std::int64_t> count, std::int64_t total) {
    const std::size_t k = w.size();
    double active_weight = 0.0;
    std::int64_t fixed = 0;
    for (std::size_t i = 0; i < k; ++i) {
      if (active_[i]) {
        active_weight += w[i];
      } else {
        fixed += wanted_[i];
      }
    }
    const double t = static_cast<double>(total - fixed);
    for (std::size_t i = 0; i < k; ++i) {
      if (!active_[i]) continue;
      wanted_[i] = active_weight > 0.0 ? static_cast<std::int64_t>(std::floor(t / active_weight * w[i])) : 0;
    }
    bool again = false;
    for (std::size_t i = 0; i < k; ++i) {
      if (active_[i] && wanted_[i] < count[i]) {
        wanted_[i] = count[i];
        active_[i] = 0;
        again = true;
      }
    }
    return again;
  }

  std::vector<double> weight_;
  std::vector<std::int64_t> wanted_;
  std::vector<unsigned char> active_;
};

}  // namespace noisebench::pso
