// The CMA-ES plugin library: CMA-ES (Hansen's tutorial, arXiv:1604.00772)
// and UH-CMA-ES (Hansen, Niederberger, Guzzella & Koumoutsakos, IEEE TEC
// 13(1), 2009) as two components sharing one schema. They differ only in
// their defaults: cmaes_native with "uncertainty_handling": true is UH-CMA-ES.
// (The plain name `cmaes` belongs to pagmo2's CMA-ES, a different code.)
#include "cmaes.hpp"

#include <noisebench/plugin.hpp>

#include <memory>
#include <string>

namespace noisebench::cmaes {

namespace {

/// population_size, reevaluation_rate and alpha_sigma default to formulas in
/// n and lambda: they have no default value and are absent unless given.
Param formula_default(Param p) {
  p.default_value = nullptr;
  return p;
}

}  // namespace

Schema schema() {
  Schema s;
  s.add(formula_default(
      Param::integer("population_size", 0, "offspring per generation lambda (one batch); absent: 4 + floor(3 ln n)")
          .at_least(2)
          .at_most(1000000)));
  s.add(Param::number("sigma0", 0.3, "initial step size as a fraction of the mean width of the initialisation box")
            .above(0.0)
            .at_most(10.0));
  s.add(Param::choice("initial_mean", "uniform", {"uniform", "centre"},
                      "initial mean: uniform in the initialisation box (initialisation stream) or its centre"));
  s.add(Param::choice("boundary", "project", {"project", "resample"},
                      "bounded problems: project an outside sample onto the box (the projection enters the update), "
                      "or draw it again up to 100 times, then project"));
  s.add(Param::choice("recommend", "mean", {"mean", "best"},
                      "recommendation: the distribution's mean, or the best believed offspring of the run"));
  s.add(Param::number("tol_x", 1e-12, "stop when sigma * max_i sqrt(C_ii) falls below this (0: never)").at_least(0.0));
  s.add(Param::boolean("uncertainty_handling", false,
                       "UH-CMA-ES: re-evaluate some offspring, measure rank changes, treat the uncertainty"));
  s.add(formula_default(
      Param::number("reevaluation_rate", 0.0,
                    "r_lambda: offspring re-evaluated per generation, as a fraction of lambda (absent: max(0.1, 2 / "
                    "lambda))")
          .at_least(0.0)
          .at_most(1.0)));
  s.add(Param::number("epsilon", 1e-7, "a re-evaluation is made at x + epsilon sigma N(0, C) (0: at x itself)")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::number("theta", 0.2, "rank-change limit: the theta/2 quantile of the possible rank changes")
            .above(0.0)
            .at_most(1.0));
  s.add(Param::number("c_s", 0.3, "learning rate of the smoothed measurement s_bar <- (1 - c_s) s_bar + c_s s")
            .above(0.0)
            .at_most(1.0));
  s.add(
      formula_default(Param::number("alpha_sigma", 0.0,
                                    "treatment: sigma <- alpha_sigma sigma while s_bar > 0 (absent: 1 + 2 / (n + 10))")
                          .above(1.0)
                          .at_most(10.0)));
  s.add(Param::choice("treatment", "evaluations", {"evaluations", "sigma"},
                      "s_bar > 0: more evaluations per candidate (up to max_evaluations, fewer again when s_bar < 0), "
                      "or sigma <- alpha_sigma sigma"));
  s.add(Param::number("alpha_evaluations", 1.5,
                      "treatment evaluations: the evaluations per candidate are multiplied (s_bar > 0) or divided "
                      "(s_bar < 0) by this")
            .above(1.0)
            .at_most(10.0));
  s.add(Param::integer("max_evaluations", 10, "treatment evaluations: evaluations per candidate at most")
            .at_least(1)
            .at_most(1000000));
  return s;
}

}  // namespace noisebench::cmaes

NOISEBENCH_PLUGIN(plugin) {
  using noisebench::cmaes::CmaEs;
  using noisebench::cmaes::schema;
  plugin.optimizer<CmaEs>("cmaes_native", "1.0.0",
                          "CMA-ES (Hansen's tutorial): CSA, rank-one and rank-mu updates, default lambda and weights",
                          schema());
  plugin.optimizer<CmaEs>(
      "uh_cmaes", "1.0.0",
      "UH-CMA-ES (Hansen et al. 2009): CMA-ES with rank-change uncertainty measurement and treatment",
      schema().with_defaults({{"uncertainty_handling", true}}));
}
