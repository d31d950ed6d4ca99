// The pagmo plugin library: the `pagmo` component (any single-objective
// pagmo2 algorithm by name) and presets that fix the algorithm.
#include "algorithms.hpp"
#include "pagmo_optimizer.hpp"

#include <noisebench/plugin.hpp>

#include <pagmo/config.hpp>

namespace {

using noisebench::Param;
using noisebench::Schema;

// Indents the algorithm table under the doc column of `noisebench describe`.
constexpr const char* kDocIndent = "                           ";

Schema schema() {
  namespace pp = noisebench::pagmo_plugin;
  Schema s;
  s.add(Param::string("algorithm", "cmaes",
                      "pagmo2 algorithm by its class name; accepted by pagmo2 " PAGMO_VERSION
                      " (options with pagmo2's defaults):" +
                          pp::algorithm_table(kDocIndent)));
  s.add(Param::integer("population_size", 0,
                       "individuals of the pagmo2 population (cmaes, xnes: lambda; pso: swarm); 0: 20, or ker for "
                       "gaco")
            .at_least(0)
            .at_most(1000000));
  s.add(Param::any("options", nlohmann::json::object(),
                   "the algorithm's constructor arguments by their pagmo2 names, e.g. {\"sigma0\": 0.3} for cmaes; "
                   "gen and seed come from the budget and the run's streams"));
  s.add(Param::choice("stochastic", "auto", {"auto", "yes", "no"},
                      "tell pagmo2 the problem is stochastic: auto = when the problem itself is (the robot task); "
                      "cmaes, xnes, sea, sga and pso_gen accept it (sea, sga, pso_gen then re-evaluate), the others "
                      "refuse it"));
  s.add(Param::choice("tolerances", "off", {"off", "pagmo"},
                      "off: ftol and xtol of cmaes, xnes, de, sade, de1220 default to 0, so the budget is the "
                      "stopping rule; pagmo: pagmo2's defaults (1e-6). Values given in options win"));
  s.add(Param::integer("report_every", 1, "report to the trace every this many generations").at_least(1));
  return s;
}

void add(noisebench::PluginBuilder& plugin, const std::string& name, const std::string& description, const Schema& s) {
  plugin.optimizer(name, "1.0.0", description, s, [name](const nlohmann::json& p) {
    return std::make_unique<noisebench::pagmo_plugin::PagmoOptimizer>(p, name);
  });
}

}  // namespace

NOISEBENCH_PLUGIN(plugin) {
  const Schema s = schema();
  add(plugin, "pagmo",
      "any single-objective pagmo2 algorithm (see `algorithm`); the budget in evaluations, the run's streams seed "
      "pagmo2, the recommendation is the best point evaluated",
      s);
  add(plugin, "cmaes", "pagmo2's CMA-ES (Hansen), population 20", s.with_defaults({{"algorithm", "cmaes"}}));
  add(plugin, "xnes", "pagmo2's exponential natural evolution strategies", s.with_defaults({{"algorithm", "xnes"}}));
  add(plugin, "de", "pagmo2's differential evolution (rand/1/exp, F 0.8, CR 0.9)",
      s.with_defaults({{"algorithm", "de"}}));
  add(plugin, "sade", "pagmo2's self-adaptive differential evolution (jDE)", s.with_defaults({{"algorithm", "sade"}}));
  add(plugin, "de1220", "pagmo2's self-adaptive DE that adapts the variant too",
      s.with_defaults({{"algorithm", "de1220"}}));
  add(plugin, "pagmo_pso", "pagmo2's PSO (constriction, lbest ring), swarm 20",
      s.with_defaults({{"algorithm", "pso"}}));
  add(plugin, "pagmo_pso_gen", "pagmo2's generational PSO (one batch per generation)",
      s.with_defaults({{"algorithm", "pso_gen"}}));
}
