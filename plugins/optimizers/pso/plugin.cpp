// The PSO plugin library: the standard PSO and the two noise-resistant presets
// of Pugh, Zhang & Martinoli (2005) as three components sharing one schema.
// The presets differ only in their defaults, so a matrix may override any
// parameter of any of them (pso_min with "aggregate": "median" is legal and
// simply a PSO that re-evaluates with the median). Two more components add
// parameters to that schema: pso_er (equal resampling, `samples`) and
// pso_ocba (OCBA after Bartz-Beielstein, Blum & Branke 2007).
#include "pso.hpp"
#include "pso_ocba.hpp"

#include <noisebench/plugin.hpp>

#include <memory>
#include <string>

namespace noisebench::pso {

Schema schema() {
  Schema s;
  s.add(Param::integer("swarm_size", 20, "number of particles N (the swarm is evaluated as one batch of N)")
            .at_least(1)
            .at_most(1000000));
  s.add(Param::number("w", 0.6, "inertia: multiplies the whole velocity bracket v + pw r1 (p - x) + nw r2 (p_n - x)")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::number("pw", 2.0, "personal weight: pull towards the particle's own best").at_least(0.0).at_most(100.0));
  s.add(Param::number("nw", 2.0, "neighbourhood weight: pull towards the best personal best of the neighbourhood")
            .at_least(0.0)
            .at_most(100.0));
  s.add(Param::choice("topology", "ring", {"ring", "global", "von_neumann", "proximity"},
                      "neighbourhood: ring (k each side, by index), global (whole swarm), von_neumann (2-D torus), "
                      "proximity (the problem's latest neighbourhood graph; fallback ring with k = 1)"));
  s.add(Param::integer("neighbours", 1, "ring only: neighbours on each side of a particle (self always included)")
            .at_least(1)
            .at_most(1000000));
  s.add(Param::number("v_init", 0.5,
                      "initial velocities are uniform in +-(upper - lower) * v_init of the initialisation box")
            .at_least(0.0)
            .at_most(1.0));
  s.add(Param::choice("boundary", "clamp_zero_velocity", {"clamp", "reflect", "clamp_zero_velocity", "none"},
                      "bounded problems: how a particle leaving the box is put back; none: it flies on and is "
                      "evaluated outside (the bounds only initialise)"));
  s.add(Param::number("v_max", 0.0,
                      "velocity clamp: |v_j| <= v_max (upper - lower) of the initialisation box after each update "
                      "(0: no clamp; 0.5 is v_max = x_max on a box symmetric about 0)")
            .at_least(0.0)
            .at_most(100.0));
  s.add(Param::boolean("neighbourhood_self", true,
                       "a particle belongs to its own neighbourhood (false: only the others, e.g. ring: i-1 and i+1)"));
  s.add(Param::choice("update", "synchronous", {"synchronous", "asynchronous"},
                      "synchronous: bests updated after the whole swarm moved; asynchronous: particle by particle, "
                      "each moved and evaluated alone (batches of one) and its bests updated at once"));
  s.add(Param::choice("neighbourhood_best", "personal_best", {"personal_best", "position"},
                      "the neighbourhood attractor: the neighbours' best personal best, or their current position "
                      "of best observed value"));
  s.add(Param::choice("coefficients", "per_dimension", {"per_dimension", "per_particle"},
                      "random r1, r2: drawn per particle and dimension, or one pair per particle shared by its "
                      "dimensions"));
  s.add(Param::boolean("reevaluate", false,
                       "re-evaluate every personal best each iteration (2N evaluations) and aggregate its history"));
  s.add(
      Param::aggregate("aggregate", "mean",
                       "with reevaluate: worst, best, mean, median or {\"power\": s} over a personal best's history"));
  return s;
}

Schema er_schema() {
  Schema s = schema();
  s.add(Param::integer("samples", 5,
                       "k: evaluations of every position per iteration; its observed value is their mean (1: pso)")
            .at_least(1)
            .at_most(1000000));
  return s;
}

}  // namespace noisebench::pso

NOISEBENCH_PLUGIN(plugin) {
  using noisebench::pso::er_schema;
  using noisebench::pso::ocba_schema;
  using noisebench::pso::Pso;
  using noisebench::pso::PsoOcba;
  using noisebench::pso::schema;
  plugin.optimizer<Pso>("pso", "1.1.0", "standard PSO (Pugh et al. 2005): personal bests are never re-evaluated",
                        schema());
  plugin.optimizer<Pso>("pso_min", "1.1.0",
                        "noise-resistant PSO: personal bests re-evaluated every iteration, believed value = worst",
                        schema().with_defaults({{"reevaluate", true}, {"aggregate", "worst"}}));
  plugin.optimizer<Pso>("pso_avg", "1.1.0",
                        "noise-resistant PSO: personal bests re-evaluated every iteration, believed value = mean",
                        schema().with_defaults({{"reevaluate", true}, {"aggregate", "mean"}}));
  // The reproduction's configuration of the paper's PSO family (docs/reproduction.md, "Ablation"):
  // the ring's neighbours are the particles on each side, velocities are clamped to x_max.
  const nlohmann::json y2005 = {{"neighbourhood_self", false}, {"v_max", 0.5}};
  plugin.optimizer<Pso>("pso_2005", "1.0.0",
                        "standard PSO as configured for the 2005 reproduction: neighbours i-1, i+1 only, |v| <= x_max",
                        schema().with_defaults(y2005));
  plugin.optimizer<Pso>("pso_min_2005", "1.0.0",
                        "pso_min as configured for the 2005 reproduction: neighbours i-1, i+1 only, |v| <= x_max",
                        schema().with_defaults(y2005).with_defaults({{"reevaluate", true}, {"aggregate", "worst"}}));
  plugin.optimizer<Pso>("pso_avg_2005", "1.0.0",
                        "pso_avg as configured for the 2005 reproduction: neighbours i-1, i+1 only, |v| <= x_max",
                        schema().with_defaults(y2005).with_defaults({{"reevaluate", true}, {"aggregate", "mean"}}));
  plugin.optimizer<Pso>("pso_er", "1.0.0",
                        "PSO with equal resampling: every position evaluated `samples` times, believed value = mean",
                        er_schema());
  plugin.optimizer<PsoOcba>(
      "pso_ocba", "1.0.0",
      "PSO with OCBA (Bartz-Beielstein et al. 2007): n0 samples per position, extra samples by OCBA", ocba_schema());
}
