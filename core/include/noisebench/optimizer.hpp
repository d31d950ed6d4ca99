/// @file optimizer.hpp
/// The Optimizer interface and what it reports.
///
/// Implemented by optimizer plugins (pso, ga, nlopt, random_search, ...);
/// called by the runner. `run` spends the Objective's budget, tells the
/// Observer about every iteration (the runner turns that into the trace:
/// evaluations, the recommendation's noise-free value, the population's mean
/// believed value) and returns its final population and recommendation.
#pragma once

#include <noisebench/objective.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <cstdint>
#include <limits>
#include <string>

namespace noisebench {

/// One iteration as the optimizer saw it.
struct IterationReport {
  std::int64_t iteration = 0;    ///< 0: the initial population; then 1, 2, ... per iteration (generation)
  std::int64_t evaluations = 0;  ///< evaluations used so far
  /// The current recommendation (e.g. the best believed personal best).
  Eigen::Ref<const Eigen::VectorXd> recommendation;
  /// The optimizer's believed value of the recommendation.
  double believed = std::numeric_limits<double>::quiet_NaN();
  /// Mean believed value of the population (PSO: the personal bests).
  double population_mean = std::numeric_limits<double>::quiet_NaN();
  /// Mean observed value of the current positions (PSO), NaN where not meaningful.
  double positions_mean = std::numeric_limits<double>::quiet_NaN();
};

/// Receives iteration reports. Implemented by the host; never throws.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_iteration(const IterationReport& report) noexcept = 0;
};

/// An Observer that ignores everything.
class NullObserver final : public Observer {
 public:
  void on_iteration(const IterationReport&) noexcept override {}
};

/// What an optimizer hands back.
struct OptimizerResult {
  Eigen::VectorXd recommendation;                              ///< the point it recommends
  double believed = std::numeric_limits<double>::quiet_NaN();  ///< its own value for it
  Eigen::MatrixXd population;                                  ///< final population, one column each (may be empty)
  Eigen::VectorXd population_believed;                         ///< believed value of each population member
  std::int64_t iterations = 0;                                 ///< iterations (generations) completed
  std::string message;                                         ///< termination reason, free text
};

/// The random streams and the observer of one run.
struct RunContext {
  Rng& init;       ///< initial population / starting point
  Rng& algorithm;  ///< everything else the optimizer draws
  Observer& observer;
};

/// An optimizer. Implementations may throw: from `check` the matrix is
/// refused (it is called during validation), from `run` the run fails with
/// the message.
class Optimizer {
 public:
  virtual ~Optimizer() = default;

  /// Refuses a problem it cannot handle by throwing ConfigError with a
  /// message saying why (e.g. no bounds and no initialisation box). Called
  /// during matrix validation, before any evaluation.
  virtual void check(const ProblemInfo& /*info*/) const {}

  /// Optimises until `objective.stopped()` (or its own stopping rule).
  virtual OptimizerResult run(Objective& objective, RunContext& context) = 0;
};

}  // namespace noisebench
