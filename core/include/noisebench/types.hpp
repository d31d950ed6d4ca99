/// @file types.hpp
/// Small vocabulary types shared by every interface: candidates, values,
/// optimisation sense and boxes.
///
/// Candidates travel as the columns of an `Eigen::MatrixXd` (rows = dimension),
/// values as an `Eigen::VectorXd` with one entry per column.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace noisebench {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// A batch of candidates, one per column (read-only view).
using CandidatesRef = Eigen::Ref<const Eigen::MatrixXd>;
/// One value per candidate (writable view).
using ValuesRef = Eigen::Ref<Eigen::VectorXd>;
/// A read-only view of values.
using ConstValuesRef = Eigen::Ref<const Eigen::VectorXd>;

/// Whether smaller or larger values are better.
enum class Sense { minimize, maximize };

/// "minimize" or "maximize".
std::string_view to_string(Sense sense) noexcept;

/// True when `a` is strictly better than `b` under `sense`.
constexpr bool better(Sense sense, double a, double b) noexcept { return sense == Sense::minimize ? a < b : a > b; }

/// The worst possible value under `sense` (+inf when minimising).
constexpr double worst_value(Sense sense) noexcept {
  return sense == Sense::minimize ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}

/// An axis-aligned box [lower, upper] (element-wise).
struct Box {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  /// Dimension of the box.
  Eigen::Index size() const noexcept { return lower.size(); }
  /// True when x lies inside (bounds included).
  bool contains(const Eigen::Ref<const Eigen::VectorXd>& x) const noexcept {
    return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
  }
  /// upper - lower.
  Eigen::VectorXd width() const { return upper - lower; }
  /// A box with the same bounds in every dimension.
  static Box uniform(Eigen::Index dimension, double lower, double upper) {
    return Box{Eigen::VectorXd::Constant(dimension, lower), Eigen::VectorXd::Constant(dimension, upper)};
  }
};

}  // namespace noisebench
