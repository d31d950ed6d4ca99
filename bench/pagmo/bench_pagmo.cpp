// bench_pagmo: what running a pagmo2 algorithm through noisebench costs per
// evaluation, next to the same algorithm called directly. Sphere-30 on
// [-5.12, 5.12]^30, noise-free, population 20, 8020 evaluations (the initial
// population, then 400 generations of 20).
//
//   pagmo/<algorithm>/sphere/d:30/plugin   the plugin through the real plugin
//                                          boundary (Registry -> sphere and
//                                          <algorithm> components ->
//                                          BudgetedObjective with a NoiseStack)
//   pagmo/<algorithm>/sphere/d:30/direct   pagmo2 alone: a pagmo user-defined
//                                          sphere (the same Eigen expression as
//                                          the functions plugin), population(prob,
//                                          20, seed), <algorithm>(400, ...,
//                                          seed).evolve(pop), the seeds the plugin
//                                          derives from the same Rng streams
//   pagmo/<algorithm>/sphere/d:30/ratio    both, interleaved run by run and timed
//                                          in thread CPU time (fair on a busy
//                                          machine); counters plugin_ns, direct_ns
//                                          (per evaluation), ratio = plugin /
//                                          direct, identical (1 when both end with
//                                          the bit-identical champion value).
// <algorithm> is cmaes and de with pagmo2's defaults as the presets set them:
// ftol = xtol = 0 (the budget is the stopping rule) and, for cmaes,
// force_bounds true (a bounded problem). Goal: ratio <= 1.10.
#include "bench_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/rng.hpp>

#include <benchmark/benchmark.h>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include <cstdint>
#include <ctime>
#include <memory>
#include <string>
#include <utility>

namespace {

constexpr int kDim = 30;
constexpr unsigned kPopulation = 20;
constexpr unsigned kGenerations = 400;
constexpr std::int64_t kBudget = kPopulation * (kGenerations + 1);
constexpr std::uint64_t kSeed = 2005;

using noisebench::bench::registry;

using noisebench::bench::thread_seconds;

/// One run of the plugin component; returns its believed best value.
class PluginRun {
 public:
  explicit PluginRun(const std::string& component)
      : problem_(registry().make_problem("sphere", {{"dimension", kDim}})),
        optimizer_(registry().make_optimizer(component, {{"population_size", kPopulation}})),
        info_(problem_->info()) {}

  double operator()() {
    noisebench::Rng init(kSeed), algorithm(kSeed + 1), problem_rng(kSeed + 2), noise_rng(kSeed + 3);
    noisebench::BudgetedObjective objective(*problem_, info_, noise_, kBudget, problem_rng, noise_rng);
    noisebench::NullObserver observer;
    noisebench::RunContext ctx{init, algorithm, observer};
    return optimizer_->run(objective, ctx).believed;
  }

 private:
  std::unique_ptr<noisebench::Problem> problem_;
  std::unique_ptr<noisebench::Optimizer> optimizer_;
  noisebench::ProblemInfo info_;
  noisebench::NoiseStack noise_;
};

/// Sphere-30 as a pagmo user-defined problem, evaluated like the functions plugin.
struct PagmoSphere {
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return {Eigen::Map<const Eigen::ArrayXd>(x.data(), kDim).square().sum()};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(kDim, -5.12), pagmo::vector_double(kDim, 5.12)};
  }
};

/// The seed the plugin hands pagmo2 from a stream seeded with `seed`.
unsigned plugin_seed(std::uint64_t seed) { return static_cast<unsigned>(noisebench::Rng(seed).next_u64() >> 32); }

pagmo::algorithm direct_algorithm(const std::string& name) {
  const unsigned seed = plugin_seed(kSeed + 1);
  if (name == "cmaes")
    return pagmo::algorithm{pagmo::cmaes(kGenerations, -1, -1, -1, -1, 0.5, 0, 0, false, true, seed)};
  return pagmo::algorithm{pagmo::de(kGenerations, 0.8, 0.9, 2, 0, 0, seed)};
}

/// One direct pagmo2 run; returns the champion's value. Counts the evaluations.
double direct_run(const std::string& name, std::uint64_t& evaluations) {
  pagmo::population pop(pagmo::problem{PagmoSphere{}}, kPopulation, plugin_seed(kSeed));
  pop = direct_algorithm(name).evolve(pop);
  evaluations += pop.get_problem().get_fevals();
  return pop.champion_f()[0];
}

void bm_plugin(benchmark::State& state, const std::string& name) {
  try {
    PluginRun run(name);
    for (auto _ : state) benchmark::DoNotOptimize(run());
    state.SetItemsProcessed(state.iterations() * kBudget);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void bm_direct(benchmark::State& state, const std::string& name) {
  std::uint64_t evaluations = 0;
  for (auto _ : state) benchmark::DoNotOptimize(direct_run(name, evaluations));
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
}

void bm_ratio(benchmark::State& state, const std::string& name) {
  try {
    PluginRun run(name);
    double plugin_s = 0, direct_s = 0;
    std::uint64_t direct_evaluations = 0;
    bool identical = true;
    for (auto _ : state) {
      const double t0 = thread_seconds();
      const double a = run();
      const double t1 = thread_seconds();
      const double b = direct_run(name, direct_evaluations);
      const double t2 = thread_seconds();
      benchmark::DoNotOptimize(a);
      benchmark::DoNotOptimize(b);
      identical = identical && a == b;
      plugin_s += t1 - t0;
      direct_s += t2 - t1;
    }
    const double plugin_ns = plugin_s / static_cast<double>(state.iterations() * kBudget) * 1e9;
    const double direct_ns = direct_s / static_cast<double>(direct_evaluations) * 1e9;
    state.counters["plugin_ns"] = plugin_ns;
    state.counters["direct_ns"] = direct_ns;
    state.counters["ratio"] = plugin_ns / direct_ns;
    state.counters["identical"] = identical ? 1.0 : 0.0;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const std::string name : {"cmaes", "de"}) {
    const std::string family = "pagmo/" + name + "/sphere/d:" + std::to_string(kDim);
    benchmark::RegisterBenchmark((family + "/plugin").c_str(), bm_plugin, name)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((family + "/direct").c_str(), bm_direct, name)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((family + "/ratio").c_str(), bm_ratio, name)
        ->Unit(benchmark::kMicrosecond)
        ->MinTime(2.0);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
