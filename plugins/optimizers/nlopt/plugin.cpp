// The nlopt plugin library: the `nlopt` component (any derivative-free NLopt
// algorithm by name) and a few presets that fix the algorithm.
#include "algorithms.hpp"
#include "nlopt_optimizer.hpp"

#include <noisebench/plugin.hpp>

namespace {

using noisebench::Param;
using noisebench::Schema;

// Indents the algorithm table under the doc column of `noisebench describe`.
constexpr const char* kDocIndent = "                           ";

Schema schema() {
  namespace np = noisebench::nlopt_plugin;
  Schema s;
  s.add(
      Param::string("algorithm", "LN_SBPLX",
                    "NLopt algorithm by name; derivative-free only (GN_* global, LN_* local). Global algorithms search "
                    "inside the bounds, or inside the initialisation box on unbounded problems. Accepted by NLopt " +
                        np::nlopt_version_text() + ":" + np::algorithm_table(kDocIndent)));
  s.add(Param::string("local_algorithm", "",
                      "local optimizer of GN_MLSL, GN_MLSL_LDS, LN_AUGLAG, LN_AUGLAG_EQ (an LN_* name); empty: "
                      "LN_COBYLA, NLopt's default. Must be empty for the other algorithms"));
  s.add(Param::number("local_xtol_rel", 1e-4, "relative x tolerance of each local search (0: off)").at_least(0.0));
  s.add(Param::number("local_ftol_rel", 1e-6, "relative f tolerance of each local search (0: off)").at_least(0.0));
  s.add(
      Param::choice("start", "center", {"center", "random"},
                    "starting point: the centre of the initialisation box, or uniform in it (initialisation stream)"));
  s.add(Param::integer("population", 0, "population of CRS2, ISRES, ESCH, MLSL (0: NLopt's default)")
            .at_least(0)
            .at_most(1000000));
  s.add(Param::number("initial_step", 0.0,
                      "initial step of local algorithms, the same in every dimension (0: NLopt's default, or a "
                      "quarter of the initialisation box on unbounded problems)")
            .at_least(0.0));
  s.add(Param::number("xtol_rel", 0.0, "stop when x moves by less than this, relatively (0: off)").at_least(0.0));
  s.add(
      Param::number("xtol_abs", 0.0, "stop when x moves by less than this in every dimension (0: off)").at_least(0.0));
  s.add(Param::number("ftol_rel", 0.0, "stop when f changes by less than this, relatively (0: off)").at_least(0.0));
  s.add(Param::number("ftol_abs", 0.0, "stop when f changes by less than this (0: off)").at_least(0.0));
  s.add(Param::any("nlopt_params", nlohmann::json::object(),
                   "algorithm-specific values passed to nlopt_set_param, an object of name -> number"));
  s.add(Param::integer("report_every", 1, "report the best point so far to the trace every this many evaluations")
            .at_least(1));
  return s;
}

void add(noisebench::PluginBuilder& plugin, const std::string& name, const std::string& description, const Schema& s) {
  plugin.optimizer<noisebench::nlopt_plugin::NloptOptimizer>(name, "1.0.0", description, s);
}

}  // namespace

NOISEBENCH_PLUGIN(plugin) {
  const Schema s = schema();
  add(plugin, "nlopt",
      "any derivative-free NLopt algorithm (see `algorithm`); the budget is maxeval, the run's algorithm stream "
      "seeds NLopt, the recommendation is NLopt's best point",
      s);
  add(plugin, "nlopt_sbplx", "NLopt LN_SBPLX (Subplex, local)", s.with_defaults({{"algorithm", "LN_SBPLX"}}));
  add(plugin, "nlopt_neldermead", "NLopt LN_NELDERMEAD (Nelder-Mead simplex, local)",
      s.with_defaults({{"algorithm", "LN_NELDERMEAD"}}));
  add(plugin, "nlopt_bobyqa", "NLopt LN_BOBYQA (quadratic models, local)",
      s.with_defaults({{"algorithm", "LN_BOBYQA"}}));
  add(plugin, "nlopt_crs2", "NLopt GN_CRS2_LM (controlled random search, global)",
      s.with_defaults({{"algorithm", "GN_CRS2_LM"}}));
  add(plugin, "nlopt_isres", "NLopt GN_ISRES (evolution strategy, global)",
      s.with_defaults({{"algorithm", "GN_ISRES"}}));
  add(plugin, "nlopt_direct_l", "NLopt GN_DIRECT_L (locally biased DIRECT, global)",
      s.with_defaults({{"algorithm", "GN_DIRECT_L"}}));
}
