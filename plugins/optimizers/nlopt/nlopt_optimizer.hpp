/// @file nlopt_optimizer.hpp
/// The `nlopt` optimizer: any derivative-free NLopt algorithm as a baseline.
///
/// S. G. Johnson, "The NLopt nonlinear-optimization package",
/// https://github.com/stevengj/nlopt (version 2.7). Each algorithm's own paper
/// is cited in NLopt's documentation; this component only drives them.
///
/// How a run maps onto NLopt (and where it departs from a plain NLopt call):
/// - NLopt always minimises. Maximisation problems are negated here (rather
///   than set_max_objective) so that a value the plugin has to invent after
///   the budget ends (+HUGE_VAL) is the worst one in both senses.
/// - Every NLopt callback evaluates one candidate as a one-column batch
///   through the Objective, so noise, counting and the budget apply. The
///   budget that is left when run() starts becomes maxeval; when it runs out
///   (or the Objective stops) the callback force-stops NLopt, which returns
///   its best point so far. Some algorithms (DIRECT, MLSL) may call the
///   objective again before they notice: those calls are not evaluated.
///   Nor are candidates outside the bounds (LN_NEWUOA ignores bounds): like
///   NLopt's own wrapper for Praxis, the callback answers them with +inf.
/// - NLopt's random stream is seeded with nlopt::srand from the run's
///   algorithm stream just before optimize(), on the calling thread. NLopt
///   keeps that stream (and the flag "srand was called") in thread-local
///   storage, so runs in parallel threads neither share nor disturb it.
/// - Unbounded problems: global algorithms get the initialisation box as
///   bounds; local ones run unbounded, start in the box, and take a quarter
///   of its width as the initial step unless `initial_step` is given.
/// - The recommendation is NLopt's best evaluation: the point with the best
///   observed (possibly noisy) value, as seen in the callback. Most
///   algorithms return exactly that point; MLSL and AUGLAG after a forced
///   stop, and the original DIRECT (rounding), return another one.
/// - An exception inside the callback is caught there, NLopt is force-stopped,
///   and the exception is rethrown after optimize() returns: nothing unwinds
///   through NLopt's C frames.
#pragma once

#include "algorithms.hpp"

#include <noisebench/optimizer.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace noisebench::nlopt_plugin {

/// Where local algorithms start.
enum class Start { center, random };

/// The resolved parameters of one `nlopt` component.
struct Settings {
  const Algorithm* algorithm = nullptr;
  const Algorithm* local = nullptr;  ///< for algorithms that take one; never null for them
  Start start = Start::center;
  int population = 0;       ///< 0: NLopt's default
  double initial_step = 0;  ///< 0: NLopt's default (a quarter of the box on unbounded problems)
  double xtol_rel = 0, xtol_abs = 0, ftol_rel = 0, ftol_abs = 0;  ///< 0: off
  double local_xtol_rel = 0, local_ftol_rel = 0;                  ///< tolerances of the local searches
  std::vector<std::pair<std::string, double>> params;             ///< nlopt_set_param values, sorted by name
  std::int64_t report_every = 1;                                  ///< observer report period in evaluations

  /// Reads resolved parameters (every schema parameter present). Throws
  /// ParameterError for a bad algorithm, local algorithm or nlopt_params entry.
  static Settings from_json(const nlohmann::json& p, const std::string& subject);
};

/// The optimizer component. Thread-compatible: one instance per run.
class NloptOptimizer final : public Optimizer {
 public:
  /// From resolved parameters; `name` names the component in parameter messages.
  NloptOptimizer(const nlohmann::json& params, const std::string& name);

  /// Refuses problems without a finite initialisation box (or bounds) of their dimension.
  void check(const ProblemInfo& info) const override;

  /// One NLopt optimisation over what is left of the budget.
  OptimizerResult run(Objective& objective, RunContext& context) override;

  const Settings& settings() const noexcept { return settings_; }

 private:
  Settings settings_;
};

/// The seed handed to nlopt::srand for a run: the upper 32 bits of the first
/// draw of the algorithm stream (NLopt's Mersenne twister keeps 32 bits).
std::uint32_t nlopt_seed(Rng& algorithm_rng);

}  // namespace noisebench::nlopt_plugin
