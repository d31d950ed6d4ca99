#include "functions.hpp"

#include <noisebench/error.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace noisebench::functions {

const char* name_of(Kind kind) noexcept {
  switch (kind) {
    case Kind::sphere:
      return "sphere";
    case Kind::rosenbrock:
      return "rosenbrock";
    case Kind::rastrigin:
      return "rastrigin";
    case Kind::griewank:
      return "griewank";
    case Kind::ackley:
      return "ackley";
  }
  return "unknown";
}

Schema schema(Kind kind) {
  Schema s;
  s.add(Param::integer("dimension", 30, "number of variables n")
            .at_least(kind == Kind::rosenbrock ? 2 : 1)
            .at_most(100000));
  s.add(Param::number("lower", -5.12, "lower bound of every variable"));
  s.add(Param::number("upper", 5.12, "upper bound of every variable (must exceed lower)"));
  return s;
}

TestFunction::TestFunction(Kind kind, const nlohmann::json& params)
    : TestFunction(kind, params.at("dimension").get<int>(), params.at("lower").get<double>(),
                   params.at("upper").get<double>()) {}

TestFunction::TestFunction(Kind kind, int dimension, double lower, double upper)
    : kind_(kind), dimension_(dimension), lower_(lower), upper_(upper) {
  if (!(lower < upper)) {
    throw ParameterError(
        fmt::format("{}: upper must be greater than lower, got lower {} and upper {}", name_of(kind), lower, upper));
  }
  if (dimension < 1 || (kind == Kind::rosenbrock && dimension < 2)) {
    throw ParameterError(
        fmt::format("{}: dimension must be >= {}, got {}", name_of(kind), kind == Kind::rosenbrock ? 2 : 1, dimension));
  }
  inv_sqrt_index_ = Eigen::ArrayXd::LinSpaced(dimension, 1.0, static_cast<double>(dimension)).rsqrt();
}

ProblemInfo TestFunction::info() const {
  ProblemInfo info;
  info.dimension = dimension_;
  info.sense = Sense::minimize;
  info.bounds = Box::uniform(dimension_, lower_, upper_);
  info.init_box = info.bounds;
  info.optimum = 0.0;
  info.has_true_value = true;
  info.stochastic = false;
  return info;
}

namespace {

[[gnu::always_inline]] inline void batch_values(Kind kind, const CandidatesRef& x, ValuesRef out) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const Eigen::Index n = x.rows();
  const Eigen::Index m = x.cols();
  // One loop per function (the choice made once per batch, not per point):
  // the batch loop is then as tight as a hand-written one.
  switch (kind) {
    case Kind::sphere:
      for (Eigen::Index j = 0; j < m; ++j) out[j] = x.col(j).array().square().sum();
      return;
    case Kind::rosenbrock:
      for (Eigen::Index j = 0; j < m; ++j) {
        const auto c = x.col(j).array();
        const auto head = c.head(n - 1);
        const auto tail = c.tail(n - 1);
        out[j] = (100.0 * (head.square() - tail).square() + (1.0 - head).square()).sum();
      }
      return;
    case Kind::rastrigin:
      for (Eigen::Index j = 0; j < m; ++j) {
        const auto c = x.col(j).array();
        out[j] = (c.square() - 10.0 * (two_pi * c).cos() + 10.0).sum();
      }
      return;
    case Kind::griewank:
      for (Eigen::Index j = 0; j < m; ++j) {
        const auto c = x.col(j).array();
        double prod = 1.0;
        for (Eigen::Index i = 0; i < n; ++i) prod *= std::cos(c[i] / std::sqrt(static_cast<double>(i + 1)));
        out[j] = 1.0 + c.square().sum() / 4000.0 - prod;
      }
      return;
    case Kind::ackley: {
      const double dn = static_cast<double>(n);
      for (Eigen::Index j = 0; j < m; ++j) {
        const auto c = x.col(j).array();
        out[j] = -20.0 * std::exp(-0.2 * std::sqrt(c.square().sum() / dn)) - std::exp((two_pi * c).cos().sum() / dn) +
                 20.0 + std::numbers::e;
      }
      return;
    }
  }
}

}  // namespace

// evaluate and evaluate_true share one body, inlined into both: a call less
// on the path of every evaluation.
[[gnu::always_inline]] inline void TestFunction::values(const CandidatesRef& x, ValuesRef out) const {
  if (x.rows() != dimension_) {
    throw EvaluationError(fmt::format("candidates have {} rows, expected dimension {}", x.rows(), dimension_));
  }
  if (kind_ == Kind::griewank) {
    const double inv = 1.0 / 4000.0;
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const auto c = x.col(j).array();
      out[j] = 1.0 + inv * c.square().sum() - (c * inv_sqrt_index_).cos().prod();
    }
    return;
  }
  batch_values(kind_, x, out);
}

void TestFunction::evaluate(const CandidatesRef& x, ValuesRef out, Rng& /*rng*/) { values(x, out); }

void TestFunction::evaluate_true(const CandidatesRef& x, ValuesRef out) { values(x, out); }

void evaluate_batch(Kind kind, const CandidatesRef& x, ValuesRef out) { batch_values(kind, x, out); }

}  // namespace noisebench::functions
