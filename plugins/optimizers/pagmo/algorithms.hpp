/// @file algorithms.hpp
/// The pagmo2 algorithms the `pagmo` component accepts, and their options, as data.
///
/// Every single-objective, unconstrained algorithm of pagmo2 2.18 that runs
/// on a box-bounded problem without gradients: bee_colony, cmaes, compass_search,
/// de, de1220, gaco, gwo, ihs, pso, pso_gen, sade, sea, sga,
/// simulated_annealing, xnes. Left out: the multi-objective ones (nsga2,
/// moead, maco, nspso), the constrained meta-algorithm cstrs_self_adaptive,
/// mbh (a wrapper around another algorithm), ipopt (needs gradients), the
/// pagmo nlopt wrapper (the nlopt plugin drives NLopt directly) and
/// null_algorithm.
///
/// Each option is one constructor argument of the pagmo2 class, under
/// pagmo2's own name, with pagmo2's default and the range its constructor
/// accepts. The number of generations and the seed are not options: the
/// budget and the run's random streams set them (pagmo_optimizer.hpp).
///
/// Example:
///   const AlgorithmSpec& a = find_algorithm("cmaes", "pagmo");
///   nlohmann::json o = resolve_options(a, {{"sigma0", 0.3}}, "pagmo");
///   pagmo::algorithm algo = a.make(o, Setup{20, 10, true, false}, 40, 7u);
#pragma once

#include <pagmo/algorithm.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace noisebench::pagmo_plugin {

/// JSON types an option takes.
enum class OptionType { integer, number, boolean, choice, integer_list };

/// One constructor argument of a pagmo2 algorithm.
struct OptionSpec {
  std::string name;
  OptionType type = OptionType::number;
  nlohmann::json pagmo_default;  ///< pagmo2's default; null: chosen per problem (see doc)
  std::string doc;
  std::optional<double> min, max;
  bool min_open = false, max_open = false;
  std::optional<double> sentinel;    ///< a value outside the range that is also accepted (-1: automatic)
  std::vector<std::string> choices;  ///< for OptionType::choice

  /// The accepted values as text: "in [0, 1]", "in (0, 1] or -1", "one of a, b".
  std::string rule() const;
  /// True when `v` (already of the right JSON type) is accepted.
  bool accepts(double v) const;
};

/// What an algorithm needs to know of a run to count its evaluations.
struct Setup {
  std::int64_t population = 0;  ///< individuals of the pagmo population
  int dimension = 0;
  bool bounded = true;      ///< the problem has hard bounds (not only an initialisation box)
  bool stochastic = false;  ///< pagmo is told the problem is stochastic
};

/// How the budget is handed to the algorithm.
enum class BudgetKind {
  generations,  ///< a `gen` argument: generations that the budget covers
  fevals,       ///< compass_search's `max_fevals`: the budget itself
  schedule,     ///< simulated_annealing: a fixed schedule per evolve call, repeated
};

/// One accepted pagmo2 algorithm.
struct AlgorithmSpec {
  std::string name;       ///< pagmo2's class name, e.g. "cmaes"
  std::string title;      ///< one line
  std::string reference;  ///< the paper pagmo2 cites
  std::vector<OptionSpec> options;
  std::int64_t min_population = 1;  ///< pagmo2's own minimum
  BudgetKind budget = BudgetKind::generations;
  bool accepts_stochastic = false;  ///< runs on a problem pagmo sees as stochastic
  bool batch = false;               ///< has set_bfe: a generation is one batch
  /// Evaluations of one generation (after the initial population); for
  /// compass_search and simulated_annealing, the period of the reports.
  std::function<std::int64_t(const Setup&, const nlohmann::json& options)> per_generation;
  /// Builds the algorithm from resolved options; `amount` is the number of
  /// generations (or max_fevals for compass_search; unused for the schedule).
  std::function<pagmo::algorithm(const nlohmann::json& options, const Setup&, std::uint64_t amount, unsigned seed)>
      make;
  /// Rules across options (e.g. stop_range < start_range); throws ParameterError.
  std::function<void(const nlohmann::json& options, const std::string& subject)> cross_check;
  /// simulated_annealing: evaluations of one evolve call.
  std::function<std::int64_t(const Setup&, const nlohmann::json& options)> per_evolve;

  const OptionSpec* find(const std::string& option) const noexcept;
};

/// Every accepted algorithm, by name.
const std::vector<AlgorithmSpec>& algorithms();

/// The names of `algorithms()`.
std::vector<std::string> algorithm_names();

/// The algorithm called `name`. Throws ParameterError
/// "<subject>: algorithm must be one of ..., got "<name>"; did you mean '...'?",
/// or says why a pagmo2 algorithm that exists is not accepted.
const AlgorithmSpec& find_algorithm(const std::string& name, const std::string& subject);

/// Checks `given` (an object of option -> value) against the algorithm's
/// options and returns every option with pagmo2's default filled in (an
/// option whose default depends on the problem stays absent unless given).
/// Throws ParameterError "<subject>: options.<name> must <rule>, got <value>",
/// with "did you mean" for an unknown name.
nlohmann::json resolve_options(const AlgorithmSpec& algorithm, const nlohmann::json& given, const std::string& subject);

/// The option table for `noisebench describe`, one line per algorithm.
std::string algorithm_table(const std::string& indent);

}  // namespace noisebench::pagmo_plugin
