/// @file ga.hpp
/// The GA family: a real-coded genetic algorithm (`ga`) and its
/// noise-resistant variant (`ga_min`), the baseline against which
/// Pugh, Zhang & Martinoli (IEEE SIS 2005) compare PSO.
///
/// One generation (P = population_size, pool = parents + children):
///   1. breed P children from the parents' current believed values:
///      two parents by roulette wheel (selection.hpp) or tournament, crossover
///      with probability pc (else the children copy the parents), per-gene
///      mutation U[-r, r) with probability pm, clamp into the bounds of a
///      bounded problem (unbounded problems are not limited);
///   2. evaluate the P children as one batch; each child's believed value is
///      its observed value (with re-evaluation: a fresh Accumulator holding it);
///   3. re-evaluation only (`reevaluate: true`; GAmin with `aggregate: worst`,
///      after Antonsson et al.): evaluate the P parents again as one batch and
///      add each value to that parent's Accumulator; its believed value is the
///      aggregate of all its evaluations (core's Aggregation);
///   4. survival: the best P believed values of the pool become the parents.
/// The initial population is uniform in the initialisation box (ctx.init)
/// and counts as generation 0; it is reported with iteration = 0.
///
/// Departures from the paper: the roulette needs a transform for
/// minimisation and negative values (selection.hpp); the paper states no
/// bound handling, here children are clamped into the box; one-point
/// crossover is the default but uniform and arithmetic crossover and
/// tournament selection are options.
///
/// Called by the runner through the plugin boundary (plugin.cpp).
#pragma once

#include "operators.hpp"
#include "selection.hpp"

#include <noisebench/aggregation.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/params.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace noisebench::ga {

/// Parent selection (the `selection` parameter).
enum class Selection { roulette, tournament };

/// The resolved parameters of one GA instance.
struct GaSettings {
  int population_size = 20;
  double crossover_probability = 0.6;
  Crossover crossover = Crossover::one_point;
  double mutation_probability = 0.05;
  double mutation_range = 0.5;
  Selection selection = Selection::roulette;
  int tournament_size = 2;
  double roulette_epsilon = 0.01;
  RouletteTransform roulette_transform = RouletteTransform::scaled;
  MutationScheme mutation = MutationScheme::per_gene;
  bool reevaluate = false;
  Aggregation aggregate = Aggregation::worst();

  /// Reads resolved parameters (every schema parameter present) and applies
  /// the rules across parameters. Throws ParameterError
  /// "<component>: <field> must <rule>, got <value>".
  static GaSettings from_json(const nlohmann::json& p, const std::string& component);
};

/// The parameter schema shared by `ga` and `ga_min` (which only changes defaults).
Schema schema();

/// The optimizer.
class Ga final : public Optimizer {
 public:
  /// `component` names the preset in parameter messages ("ga", "ga_min").
  Ga(const nlohmann::json& params, const std::string& component);

  /// Throws ConfigError when the problem has neither bounds nor an
  /// initialisation box, or a box of the wrong dimension.
  void check(const ProblemInfo& info) const override;

  /// Runs generations until the budget is spent or an evaluation fails.
  OptimizerResult run(Objective& objective, RunContext& context) override;

 private:
  GaSettings s_;
};

}  // namespace noisebench::ga
