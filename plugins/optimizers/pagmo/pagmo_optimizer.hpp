/// @file pagmo_optimizer.hpp
/// The `pagmo` optimizer: a pagmo2 single-objective algorithm as a baseline.
///
/// F. Biscani, D. Izzo, "A parallel global multiobjective framework for
/// optimization: pagmo", J. Open Source Software 5(53), 2338 (2020); pagmo2
/// 2.18. Each algorithm's own paper is listed in algorithms.cpp and
/// docs/pagmo.md; this component only drives them.
///
/// How a run maps onto pagmo2 (and where it departs from calling pagmo2 directly):
/// - pagmo2 sees a user-defined problem whose fitness is noisebench's
///   Objective: every evaluation goes through it, so noise, counting and the
///   budget apply. pagmo2 minimises; maximisation problems are negated.
/// - The initial population (`population_size` uniform points, pagmo2's own
///   population constructor) is evaluated as one batch, through a batch
///   evaluator; pagmo2 draws the same points with or without one. pso_gen
///   and gaco, which accept a batch evaluator, get one too: each generation
///   is one batch, with the same results as without it. No thread pool.
/// - The budget: evolve is called with the number of whole generations that
///   the remaining budget covers (compass_search: max_fevals = the budget).
///   What is left after them (less than a generation) and the rest of the
///   budget after pagmo2's own stopping rule ended evolve early are spent by
///   further evolve calls on the returned population, as an island would.
///   The run stops exactly at the budget: the fitness call that finds it spent
///   unwinds out of evolve (pagmo2 is C++; nothing foreign is crossed).
/// - The recommendation is the best point evaluated, with its observed
///   (possibly noisy) value: on a noise-free problem, pagmo2's champion.
/// - Seeds: the population from the run's initialisation stream, the
///   algorithm from its algorithm stream (32 bits each, pagmo2's `unsigned`).
/// - Bounds: the problem's bounds, or its initialisation box on an unbounded
///   problem (which then bounds the search).
/// - Stochastic problems: pagmo2 is told (a `set_seed` member) when the
///   problem itself is stochastic (`stochastic: "auto"`), or as `stochastic`
///   says. Algorithms that refuse stochastic problems are refused in check()
///   with pagmo2's own reason, before any evaluation.
#pragma once

#include "algorithms.hpp"

#include <noisebench/optimizer.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace noisebench::pagmo_plugin {

/// Whether pagmo2 is told that the problem is stochastic.
enum class Stochastic { automatic, yes, no };

/// The resolved parameters of one `pagmo` component.
struct Settings {
  const AlgorithmSpec* algorithm = nullptr;
  nlohmann::json options;       ///< resolved: every option with a fixed default present
  std::int64_t population = 0;  ///< 0: automatic (20; gaco: its ker)
  Stochastic stochastic = Stochastic::automatic;
  std::int64_t report_every = 1;  ///< observer report period in generations
  bool pagmo_tolerances = false;  ///< keep pagmo2's ftol / xtol defaults (else 0: the budget stops)

  /// Reads resolved parameters. Throws ParameterError for a bad algorithm,
  /// option or population size.
  static Settings from_json(const nlohmann::json& p, const std::string& subject);

  /// The population size for this problem.
  std::int64_t population_size() const;
  /// True when pagmo2 is told that a problem with these facts is stochastic.
  bool stochastic_for(const ProblemInfo& info) const;
};

/// The optimizer component. Thread-compatible: one instance per run; runs in
/// parallel threads share nothing.
class PagmoOptimizer final : public Optimizer {
 public:
  PagmoOptimizer(const nlohmann::json& params, std::string subject);

  /// Refuses a problem without bounds or initialisation box, and any problem
  /// the algorithm refuses (pagmo2's reason), without evaluating anything.
  void check(const ProblemInfo& info) const override;

  OptimizerResult run(Objective& objective, RunContext& context) override;

  const Settings& settings() const noexcept { return settings_; }

 private:
  Settings settings_;
  std::string subject_;
};

/// The 32-bit seed pagmo2 takes, from one draw of a stream.
unsigned pagmo_seed(Rng& rng);

}  // namespace noisebench::pagmo_plugin
