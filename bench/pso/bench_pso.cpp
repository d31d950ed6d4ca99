// bench_pso: what the PSO plugin costs per evaluation on sphere-30 (20
// particles, ring k = 1, 8000 evaluations: the 2005 paper's setting), measured
// through the real plugin boundary (Registry -> sphere and pso components ->
// BudgetedObjective with a NoiseStack), next to a plain loop of the same update
// rule written inline here: same Rng streams, same draw order (one 64-bit draw
// per particle and dimension, r1 from its high and r2 from its low 32 bits),
// same boundary rule (clamp and zero the velocity), the sphere evaluated inline.
// When pagmo2 is found at configure time (NOISEBENCH_BENCH_PAGMO), the same
// program also runs pagmo2's own PSO on a pagmo user-defined sphere-30.
//
//   pso/sphere/d:30/plugin   the plugin run, timed by Google Benchmark
//   pso/sphere/d:30/hand     the hand-written loop
//   pso/sphere/d:30/plugin_2005  the plugin `pso_2005` (velocity clamp
//                            v_max 0.5, neighbours i-1 and i+1 without i), as
//                            the 2005 reproduction runs it
//   pso/sphere/d:30/pagmo2   pagmo::pso, variant 5 (pagmo's "canonical" PSO:
//                            v <- w (v + eta1 r1 (p - x) + eta2 r2 (g - x)), r1
//                            and r2 drawn per dimension, the rule above),
//                            neighb_type 2 (lbest: a ring by index) with
//                            neighb_param 2 (pagmo's radius k = neighb_param / 2
//                            = 1 neighbour on each side), w = 0.6, eta1 = eta2
//                            = 2.0, max_vel 0.5 (pagmo's default), memory false;
//                            population 20, 400 generations, bounds
//                            [-5.12, 5.12]^30. Its cost per evaluation counts
//                            the problem's actual fevals (8020: the initial
//                            population of 20, then 400 x 20), and includes
//                            creating the population. pagmo draws and limits
//                            velocities its own way, so its result differs.
//                            Each pagmo run alternates with one plugin run,
//                            both timed in thread CPU time; counters pagmo_ns,
//                            plugin_ns (per evaluation) and pagmo_over_plugin
//                            = pagmo_ns / plugin_ns.
//   pso/sphere/d:30/ratio    plugin and hand, interleaved run by run and timed
//                            in thread CPU time (fair on a busy machine);
//                            counters plugin_ns, hand_ns (per evaluation),
//                            ratio = plugin / hand, and identical (1 when both
//                            end with the bit-identical best value).
// Goals: ratio <= 1.1 and pagmo_over_plugin >= 8.
#include "bench_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/rng.hpp>

#include <benchmark/benchmark.h>

#if defined(NOISEBENCH_BENCH_PAGMO)
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#endif

#include <cstdint>
#include <ctime>
#include <memory>
#include <string>
#include <utility>

namespace {

constexpr int kDim = 30;
constexpr int kSwarm = 20;
constexpr std::int64_t kBudget = 8000;
constexpr std::uint64_t kSeed = 2005;

using noisebench::bench::registry;

/// One run of the plugin; returns its believed best value.
class PluginRun {
 public:
  explicit PluginRun(const std::string& plugin = "pso")
      : problem_(registry().make_problem("sphere", {{"dimension", kDim}})),
        optimizer_(registry().make_optimizer(plugin, {{"swarm_size", kSwarm}})),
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
  noisebench::NoiseStack noise_;  // noise-free: the cost measured is the optimizer's
};

/// The same PSO written as one plain loop, no plugin, no objective.
double hand_run() {
  const double lo = -5.12, hi = 5.12, w = 0.6, pw = 2.0, nw = 2.0, reach = (hi - lo) * 0.5;
  noisebench::Rng init(kSeed), algorithm(kSeed + 1);
  Eigen::MatrixXd x(kDim, kSwarm), v(kDim, kSwarm), p(kDim, kSwarm);
  Eigen::VectorXd fx(kSwarm), fp(kSwarm);
  int nbest[kSwarm];
  for (int i = 0; i < kSwarm; ++i)
    for (int j = 0; j < kDim; ++j) x(j, i) = init.uniform(lo, hi);
  for (int i = 0; i < kSwarm; ++i)
    for (int j = 0; j < kDim; ++j) v(j, i) = algorithm.uniform(-reach, reach);
  for (int i = 0; i < kSwarm; ++i) fx[i] = x.col(i).array().square().sum();
  p = x;
  fp = fx;
  std::int64_t used = kSwarm;
  while (used < kBudget) {
    for (int i = 0; i < kSwarm; ++i) {
      const int l = (i + kSwarm - 1) % kSwarm, r = (i + 1) % kSwarm;
      int b = i;
      for (int j : {l, r}) {
        if (fp[j] < fp[b] || (fp[j] == fp[b] && j < b)) b = j;
      }
      nbest[i] = b;
    }
    for (int i = 0; i < kSwarm; ++i) {
      for (int j = 0; j < kDim; ++j) {
        const std::uint64_t u = algorithm.next_u64();
        const double r1 = static_cast<double>(u >> 32) * 0x1p-32;
        const double r2 = static_cast<double>(u & 0xFFFFFFFFu) * 0x1p-32;
        v(j, i) = w * (v(j, i) + pw * r1 * (p(j, i) - x(j, i)) + nw * r2 * (p(j, nbest[i]) - x(j, i)));
        x(j, i) += v(j, i);
        if (x(j, i) < lo || x(j, i) > hi) {
          x(j, i) = x(j, i) < lo ? lo : hi;
          v(j, i) = 0.0;
        }
      }
    }
    const int n = static_cast<int>(std::min<std::int64_t>(kSwarm, kBudget - used));
    for (int i = 0; i < n; ++i) fx[i] = x.col(i).array().square().sum();
    used += n;
    for (int i = 0; i < n; ++i) {
      if (fx[i] < fp[i]) {
        p.col(i) = x.col(i);
        fp[i] = fx[i];
      }
    }
  }
  return fp.minCoeff();
}

#if defined(NOISEBENCH_BENCH_PAGMO)
/// Sphere-30 as a pagmo user-defined problem.
struct PagmoSphere {
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double f = 0.0;
    for (const double xi : x) f += xi * xi;
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(kDim, -5.12), pagmo::vector_double(kDim, 5.12)};
  }
};

/// One run of pagmo2's PSO in the setting above; returns the evaluations the
/// problem counted and stores the best value found.
std::uint64_t pagmo_run(double& best) {
  constexpr unsigned kGenerations = 400, kVariant = 5, kLbest = 2, kNeighbParam = 2;
  const pagmo::algorithm algorithm{pagmo::pso(kGenerations, 0.6, 2.0, 2.0, 0.5, kVariant, kLbest, kNeighbParam, false,
                                              static_cast<unsigned>(kSeed))};
  pagmo::population pop{pagmo::problem{PagmoSphere{}}, kSwarm, static_cast<unsigned>(kSeed)};
  pop = algorithm.evolve(pop);
  best = pop.champion_f()[0];
  return pop.get_problem().get_fevals();
}
#endif

void report_per_eval(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * kBudget);
  // Seconds (CPU) per evaluation, printed with an SI prefix (e.g. 140ns).
  state.counters["per_eval"] = benchmark::Counter(
      static_cast<double>(kBudget), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// One plugin's runs: `pso`, or `pso_2005` (the same swarm with the velocity
/// clamp v_max 0.5 and the neighbourhood without the particle itself, as the
/// reproduction runs it).
void bm_plugin(benchmark::State& state, const char* plugin) {
  try {
    PluginRun run(plugin);
    for (auto _ : state) benchmark::DoNotOptimize(run());
    report_per_eval(state);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void bm_hand(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(hand_run());
  report_per_eval(state);
}

/// CPU time of this thread: unlike wall time it does not count the time the
/// machine spends on other work, which matters on a shared build host.
using noisebench::bench::thread_seconds;

#if defined(NOISEBENCH_BENCH_PAGMO)
/// pagmo2's runs are what Google Benchmark times; between them the plugin runs
/// once with the clock paused, so that both are timed in thread CPU time under
/// the same conditions (counters pagmo_ns, plugin_ns, pagmo_over_plugin).
void bm_pagmo(benchmark::State& state) {
  try {
    PluginRun run;
    std::uint64_t evals = 0;
    double best = 0.0, pagmo_s = 0, plugin_s = 0;
    for (auto _ : state) {
      const double t0 = thread_seconds();
      evals += pagmo_run(best);
      const double t1 = thread_seconds();
      benchmark::DoNotOptimize(best);
      state.PauseTiming();
      const double t2 = thread_seconds();
      benchmark::DoNotOptimize(run());
      plugin_s += thread_seconds() - t2;
      state.ResumeTiming();
      pagmo_s += t1 - t0;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(evals));
    // Seconds (CPU) per evaluation, from the fevals pagmo's problem counted.
    state.counters["per_eval"] =
        benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    const double pagmo_ns = pagmo_s / static_cast<double>(evals) * 1e9;
    const double plugin_ns = plugin_s / static_cast<double>(state.iterations() * kBudget) * 1e9;
    state.counters["pagmo_ns"] = pagmo_ns;
    state.counters["plugin_ns"] = plugin_ns;
    state.counters["pagmo_over_plugin"] = pagmo_ns / plugin_ns;
    state.counters["best"] = best;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}
#endif

void bm_ratio(benchmark::State& state) {
  try {
    PluginRun run;
    double plugin_s = 0, hand_s = 0;
    bool identical = true;
    for (auto _ : state) {
      const double t0 = thread_seconds();
      const double a = run();
      const double t1 = thread_seconds();
      const double b = hand_run();
      const double t2 = thread_seconds();
      benchmark::DoNotOptimize(a);
      benchmark::DoNotOptimize(b);
      identical = identical && a == b;
      plugin_s += t1 - t0;
      hand_s += t2 - t1;
    }
    const double evals = static_cast<double>(state.iterations() * kBudget);
    state.counters["plugin_ns"] = plugin_s / evals * 1e9;
    state.counters["hand_ns"] = hand_s / evals * 1e9;
    state.counters["ratio"] = plugin_s / hand_s;
    state.counters["identical"] = identical ? 1.0 : 0.0;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string family = "pso/sphere/d:" + std::to_string(kDim);
  benchmark::RegisterBenchmark((family + "/plugin").c_str(), bm_plugin, "pso")->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((family + "/hand").c_str(), bm_hand)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark((family + "/plugin_2005").c_str(), bm_plugin, "pso_2005")->Unit(benchmark::kMicrosecond);
#if defined(NOISEBENCH_BENCH_PAGMO)
  benchmark::RegisterBenchmark((family + "/pagmo2").c_str(), bm_pagmo)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
#endif
  benchmark::RegisterBenchmark((family + "/ratio").c_str(), bm_ratio)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
