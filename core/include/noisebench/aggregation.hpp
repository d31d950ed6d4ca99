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
/// log sum); only `median` keeps the list of values.
///
/// Example:
///   auto agg = noisebench::Aggregation::parse(nlohmann::json("worst"));
///   noisebench::Accumulator acc;
///   acc.add(agg, 3.0); acc.add(agg, 5.0);
///   double v = acc.value(agg, noisebench::Sense::minimize);   // 5.0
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

/// The running state of one candidate's repeated evaluations.
class Accumulator {
 public:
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
  void add(const Aggregation& agg, double v) {
    ++count_;
    sum_ += v;
    min_ = std::min(min_, v);
    max_ = std::max(max_, v);
    switch (agg.kind()) {
      case Aggregation::Kind::median:
        values_.push_back(v);
        break;
      case Aggregation::Kind::power:
        if (!(v > 0.0)) throw_not_positive(agg, v);
        if (agg.exponent() == 0.0) {
          power_sum_ += std::log(v);
        } else if (std::isfinite(agg.exponent())) {
          power_sum_ += std::pow(v, agg.exponent());
        }
        break;
      default:
        break;
    }
  }

  /// The aggregate of every value added since the last reset (NaN when none).
  double value(const Aggregation& agg, Sense sense) const;

  std::int64_t count() const noexcept { return count_; }
  double sum() const noexcept { return sum_; }
  double min() const noexcept { return min_; }
  double max() const noexcept { return max_; }

  /// Reserves room for n values (median only), so that adding stays allocation-free.
  void reserve(const Aggregation& agg, std::size_t n) {
    if (agg.needs_history()) values_.reserve(n);
  }

 private:
  [[noreturn]] static void throw_not_positive(const Aggregation& agg, double v);

  std::int64_t count_ = 0;
  double sum_ = 0.0;
  double power_sum_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
  mutable std::vector<double> values_;  // median only; value() partially sorts a copy-free view
};

}  // namespace noisebench
