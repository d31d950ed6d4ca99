/// @file aggregation.hpp
/// Combining repeated noisy evaluations of one candidate.
///
/// Used by the noise-resistant optimizers (PSOmin/PSOavg re-evaluate personal
/// bests, GAmin re-evaluates parents) through `Accumulator`, and by the
/// assessment step. Rules:
///   worst, best  follow the problem's sense (minimising: worst = largest);
///   mean, median the usual ones;
///   power mean   P_s = ((1/n) sum v_i^s)^(1/s), s = -inf (min), 0 (geometric),
///                +inf (max); defined for positive values only.
/// The running state is O(1) per candidate (count, sum, min, max, a power or
/// log sum); only `median` keeps the list of values (kept sorted as they
/// arrive, so that reading the median changes nothing).
///
/// Example:
///   auto agg = noisebench::Aggregation::parse(nlohmann::json("worst"));
///   noisebench::Accumulator acc(agg);
///   acc.add(3.0); acc.add(5.0);
///   double v = acc.value(noisebench::Sense::minimize);   // 5.0
#pragma once

#include <noisebench/error.hpp>
#include <noisebench/types.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace noisebench {

/// Which aggregation to apply (a value type).
class Aggregation {
 public:
  enum class Kind { worst, best, mean, median, power };

  Aggregation() = default;
  static Aggregation worst() { return Aggregation(Kind::worst, 0.0); }
  static Aggregation best() { return Aggregation(Kind::best, 0.0); }
  static Aggregation mean() { return Aggregation(Kind::mean, 1.0); }
  static Aggregation median() { return Aggregation(Kind::median, 0.0); }
  /// Power mean with exponent s (may be +-infinity).
  static Aggregation power(double s) { return Aggregation(Kind::power, s); }

  /// Parses "worst" | "best" | "mean" | "median" | {"power": s} where s is a
  /// number or "inf" / "-inf". Throws ParameterError naming the value.
  static Aggregation parse(const nlohmann::json& spec);

  Kind kind() const noexcept { return kind_; }
  double exponent() const noexcept { return exponent_; }
  bool needs_history() const noexcept { return kind_ == Kind::median; }

  /// "worst", "mean", "power(-inf)", ... (parse(to_json()) round-trips).
  std::string name() const;
  nlohmann::json to_json() const;

  /// Aggregates a whole list at once.
  double combine(const ConstValuesRef& values, Sense sense) const;

 private:
  Aggregation(Kind kind, double exponent) : kind_(kind), exponent_(exponent) {}
  static std::string did_you_mean_hint(const std::string& s);
  Kind kind_ = Kind::mean;
  double exponent_ = 1.0;
};

/// The running state of one candidate's repeated evaluations under one
/// Aggregation (given at construction).
class Accumulator {
 public:
  /// An empty history aggregated by `agg` (default: mean).
  explicit Accumulator(Aggregation agg = Aggregation::mean()) noexcept : agg_(agg) {}

  const Aggregation& aggregation() const noexcept { return agg_; }

  /// Starts a fresh history (a replaced personal best, a new child).
  void reset() noexcept {
    count_ = 0;
    sum_ = 0.0;
    power_sum_ = 0.0;
    min_ = std::numeric_limits<double>::infinity();
    max_ = -std::numeric_limits<double>::infinity();
    values_.clear();
  }

  /// Adds one evaluation. Throws ParameterError for a power mean handed a
  /// value that is not positive.
  void add(double v) {
    ++count_;
    sum_ += v;
    min_ = std::min(min_, v);
    max_ = std::max(max_, v);
    switch (agg_.kind()) {
      case Aggregation::Kind::median:
        // Sorted insertion: O(n) like the selection it replaces, and value() stays read-only.
        values_.insert(std::upper_bound(values_.begin(), values_.end(), v), v);
        break;
      case Aggregation::Kind::power:
        if (!(v > 0.0)) throw_not_positive(v);
        if (agg_.exponent() == 0.0) {
          power_sum_ += std::log(v);
        } else if (std::isfinite(agg_.exponent())) {
          power_sum_ += std::pow(v, agg_.exponent());
        }
        break;
      default:
        break;
    }
  }

  /// The aggregate of every value added since the last reset (NaN when none).
  double value(Sense sense) const noexcept;

  std::int64_t count() const noexcept { return count_; }
  double sum() const noexcept { return sum_; }
  double min() const noexcept { return min_; }
  double max() const noexcept { return max_; }

  /// Reserves room for n values (median only), so that adding stays allocation-free.
  void reserve(std::size_t n) {
    if (agg_.needs_history()) values_.reserve(n);
  }

 private:
  [[noreturn]] void throw_not_positive(double v) const;

  Aggregation agg_;
  std::int64_t count_ = 0;
  double sum_ = 0.0;
  double power_sum_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
  std::vector<double> values_;  // median only, sorted
};

}  // namespace noisebench
