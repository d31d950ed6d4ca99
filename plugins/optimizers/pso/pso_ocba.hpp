/// @file pso_ocba.hpp
/// PSO with Optimal Computing Budget Allocation (the `pso_ocba` component).
///
/// Bartz-Beielstein, T., Blum, D. & Branke, J. (2007). "Particle swarm
/// optimization and sequential sampling in noisy environments." In
/// Metaheuristics: Progress in Complex Systems Optimization, Springer.
/// OCBA: Chen et al. (2000), see ocba.hpp.
///
/// Every iteration has a fixed sampling budget: each new position is first
/// evaluated n0 times (`initial_samples`), then `extra_samples` more samples
/// are spent in increments of delta (`increment`), each increment allocated by
/// OCBA (ocba.hpp) over the candidates whose ranking decides whom the swarm
/// follows: the N new positions and the N personal bests (iteration 0: the N
/// initial positions). A personal best keeps its samples for as long as it is
/// the personal best, so its mean sharpens over the iterations in which OCBA
/// finds it worth sampling (iteration 0, with `ocba_at_start`, allocates
/// among the initial positions). After the increments, a position whose sample
/// mean beats its particle's personal best's mean replaces it (with its
/// samples); believed values are sample means. Then the swarm moves exactly
/// as the standard PSO (pso.hpp) does.
///
/// `ocba_scope` says which best OCBA identifies: `swarm` (one allocation over
/// all 2N candidates: the swarm's best, the paper's global-best setting) or
/// `neighbourhood` (the increments go round the particles in index order;
/// increment r identifies the best of particle r mod N's neighbourhood among
/// its members' positions and personal bests).
///
/// Budget: an iteration costs at most n0 N + extra_samples; less when OCBA
/// finds nothing uncertain (all variances zero, e.g. without noise): then the
/// rest of the iteration's extra samples is not spent. A budget running out
/// mid-batch ends the run after that iteration's comparison; a position
/// without all its n0 samples does not compete.
#pragma once

#include "ocba.hpp"
#include "pso.hpp"

#include <noisebench/initialisation.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/params.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace noisebench::pso {

/// Which best OCBA's increments aim to identify.
enum class OcbaScope { swarm, neighbourhood };

/// pso_ocba's parameters beyond the PSO family's.
struct OcbaSettings {
  int initial_samples = 2;          ///< n0: samples of every new position
  std::int64_t extra_samples = 60;  ///< samples per iteration allocated by OCBA
  std::int64_t increment = 5;       ///< delta: samples per OCBA allocation
  OcbaScope scope = OcbaScope::swarm;
  double variance_floor = 0.0;  ///< sample variances below it count as it
  bool ocba_at_start = true;    ///< iteration 0 spends its extra samples among the initial positions

  static OcbaSettings from_json(const nlohmann::json& p);
};

/// pso_ocba's schema: schema() plus the parameters of OcbaSettings.
Schema ocba_schema();

/// One PSO-OCBA instance.
class PsoOcba final : public Optimizer {
 public:
  /// Throws ParameterError for `reevaluate: true` or an aggregate other than
  /// mean (OCBA decides the re-sampling and compares sample means).
  PsoOcba(const nlohmann::json& params, const std::string& name);

  void check(const ProblemInfo& info) const override { require_initialisation_box(info); }
  OptimizerResult run(Objective& objective, RunContext& context) override;

  const Settings& settings() const noexcept { return s_; }
  const OcbaSettings& ocba_settings() const noexcept { return o_; }

 private:
  std::string name_;
  Settings s_;
  OcbaSettings o_;
};

}  // namespace noisebench::pso
