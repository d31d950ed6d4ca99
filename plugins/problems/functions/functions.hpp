/// @file functions.hpp
/// The classic test functions of the 2005 paper (and a few more).
///
/// sphere      sum x_i^2
/// rosenbrock  sum_{i=1}^{n-1} 100 (x_i^2 - x_{i+1})^2 + (1 - x_i)^2
/// rastrigin   sum x_i^2 - 10 cos(2 pi x_i) + 10
/// griewank    1 + (1/4000) sum x_i^2 - prod cos(x_i / sqrt(i)), i from 1
/// ackley      -20 exp(-0.2 sqrt(mean x_i^2)) - exp(mean cos(2 pi x_i)) + 20 + e
/// All have dimension n (default 30), the box [lower, upper]^n (default
/// [-5.12, 5.12]), are minimised, and have the known optimum 0. A batch is
/// evaluated with Eigen array expressions, column by column of the batch, and
/// allocates nothing per call (Griewank's 1/sqrt(i) is precomputed).
#pragma once

#include <noisebench/params.hpp>
#include <noisebench/problem.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace noisebench::functions {

enum class Kind { sphere, rosenbrock, rastrigin, griewank, ackley };

/// A test function instance.
class TestFunction final : public Problem {
 public:
  /// From resolved parameters: dimension, lower, upper.
  TestFunction(Kind kind, const nlohmann::json& params);
  TestFunction(Kind kind, int dimension, double lower, double upper);

  ProblemInfo info() const override;
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) override;
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override;

  Kind kind() const noexcept { return kind_; }

 private:
  void values(const CandidatesRef& x, ValuesRef out) const;

  Kind kind_;
  int dimension_;
  double lower_, upper_;
  Eigen::ArrayXd inv_sqrt_index_;  // griewank
};

/// The component name of each kind ("sphere", ...).
const char* name_of(Kind kind) noexcept;

/// The parameter schema every test function shares.
Schema schema(Kind kind);

/// Evaluates one kind on a batch directly (no object; used by benchmarks).
void evaluate_batch(Kind kind, const CandidatesRef& x, ValuesRef out);

}  // namespace noisebench::functions
