// The GA plugin: parameter schema, settings, problem check and the two
// presets `ga` (Pugh, Zhang & Martinoli 2005, Table 1 settings) and `ga_min`
// (the same with parents re-evaluated, believed value = worst evaluation).
// The robot-task settings of the paper's Table 7 are plain overrides:
//   {"population_size": 60, "crossover_probability": 0.2,
//    "mutation_probability": 0.15, "mutation_range": 5.0}
#include "ga.hpp"
#include "selection.hpp"

#include <noisebench/error.hpp>
#include <noisebench/initialisation.hpp>
#include <noisebench/plugin.hpp>

#include <memory>
#include <string>
#include <utility>

namespace noisebench::ga {

Schema schema() {
  Schema s;
  s.add(Param::integer("population_size", 20, "parents P; each generation breeds P children")
            .at_least(2)
            .at_most(1000000));
  s.add(Param::number("crossover_probability", 0.6, "probability pc that a pair of parents is crossed over")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::choice("crossover", "one_point", {"one_point", "uniform", "arithmetic"}, "crossover operator"));
  s.add(Param::number("mutation_probability", 0.05, "per-gene probability pm of adding U[-r, r]")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::number("mutation_range", 0.5, "half-width r of the uniform mutation").at_least(0.0));
  s.add(Param::choice("mutation", "per_gene", {"per_gene", "per_individual", "one_gene"},
                      "where pm applies: each gene (per_gene), the child as a whole, then every gene is perturbed "
                      "(per_individual), or the child, then one uniformly chosen gene (one_gene)"));
  s.add(Param::choice("selection", "roulette", {"roulette", "tournament"},
                      "parent selection: fitness-proportionate roulette wheel or tournament"));
  s.add(Param::integer("tournament_size", 2, "candidates per tournament (selection: tournament), at most P")
            .at_least(2)
            .at_most(1000000));
  s.add(Param::number("roulette_epsilon", kDefaultRouletteEpsilon,
                      "roulette weight of the worst parent, in units of the parents' value spread")
            .above(0.0)
            .at_most(1000000.0));
  s.add(Param::choice("roulette_transform", "scaled", {"scaled", "inverse", "rank"},
                      "roulette weights from believed values: scaled |v - worst| / spread + epsilon, "
                      "inverse 1 / (1 + |v - best|), or rank (best P, worst 1)"));
  s.add(Param::boolean("reevaluate", false, "evaluate the parents again every generation (GAmin)"));
  s.add(Param::aggregate("aggregate", "worst",
                         "how a re-evaluated parent's evaluations combine into its believed value"));
  return s;
}

GaSettings GaSettings::from_json(const nlohmann::json& p, const std::string& component) {
  GaSettings s;
  s.population_size = p.at("population_size").get<int>();
  s.crossover_probability = p.at("crossover_probability").get<double>();
  const auto crossover = p.at("crossover").get<std::string>();
  s.crossover = crossover == "uniform"      ? Crossover::uniform
                : crossover == "arithmetic" ? Crossover::arithmetic
                                            : Crossover::one_point;
  s.mutation_probability = p.at("mutation_probability").get<double>();
  s.mutation_range = p.at("mutation_range").get<double>();
  s.selection = p.at("selection").get<std::string>() == "tournament" ? Selection::tournament : Selection::roulette;
  s.tournament_size = p.at("tournament_size").get<int>();
  s.roulette_epsilon = p.at("roulette_epsilon").get<double>();
  const auto transform = p.at("roulette_transform").get<std::string>();
  s.roulette_transform = transform == "inverse" ? RouletteTransform::inverse
                         : transform == "rank"  ? RouletteTransform::rank
                                                : RouletteTransform::scaled;
  const auto scheme = p.at("mutation").get<std::string>();
  s.mutation = scheme == "per_individual" ? MutationScheme::per_individual
               : scheme == "one_gene"     ? MutationScheme::one_gene
                                          : MutationScheme::per_gene;
  s.reevaluate = p.at("reevaluate").get<bool>();
  try {
    s.aggregate = Aggregation::parse(p.at("aggregate"));
  } catch (const ParameterError& e) {
    throw ParameterError(component + ": " + e.what());
  }
  if (s.selection == Selection::tournament && s.tournament_size > s.population_size) {
    throw ParameterError(component + ": tournament_size must be <= population_size (" +
                         std::to_string(s.population_size) + "), got " + std::to_string(s.tournament_size));
  }
  return s;
}

Ga::Ga(const nlohmann::json& params, const std::string& component) : s_(GaSettings::from_json(params, component)) {}

void Ga::check(const ProblemInfo& info) const { require_initialisation_box(info); }

}  // namespace noisebench::ga

NOISEBENCH_PLUGIN(plugin) {
  using noisebench::ga::Ga;
  const noisebench::Schema schema = noisebench::ga::schema();
  plugin.optimizer<Ga>("ga", "1.0.0",
                       "genetic algorithm: roulette selection, one-point crossover, uniform mutation, "
                       "best P of parents and children survive",
                       schema);
  plugin.optimizer<Ga>("ga_min", "1.0.0",
                       "noise-resistant GA: parents re-evaluated every generation, believed value = worst evaluation",
                       schema.with_defaults({{"reevaluate", true}, {"aggregate", "worst"}}));
}
