// bench_cmaes: what the native CMA-ES (component cmaes_native) costs per
// evaluation on sphere-30 and sphere-100 with its default lambda (14 and 17),
// measured through the real plugin boundary (Registry -> sphere and
// cmaes_native components -> BudgetedObjective with an empty NoiseStack),
// next to pagmo2's CMA-ES in the same program when pagmo2 is found at
// configure time (NOISEBENCH_BENCH_PAGMO).
//
//   cmaes/sphere/d:<n>/plugin   the plugin run, timed by Google Benchmark
//   cmaes/sphere/d:<n>/pagmo2   pagmo::cmaes with its own defaults for the
//                               learning rates (cc = cs = c1 = cmu = -1: the
//                               same formulas), sigma0 = 0.3 (pagmo starts
//                               from C = diag(width^2), so its first steps
//                               are 0.3 box widths, like the plugin's default
//                               sigma0), ftol = xtol = 0 (never
//                               stops early), force_bounds false (the
//                               optimum lies well inside the box, samples
//                               rarely leave it after the first generations),
//                               on a pagmo user-defined sphere-<n>, population
//                               lambda, G generations. Its cost per evaluation
//                               counts the problem's actual fevals (lambda for
//                               the initial population, then G x lambda) and
//                               includes creating the population.
//                               Each pagmo run alternates with one plugin run
//                               of the same evaluations, both timed in thread
//                               CPU time; counters pagmo_ns, plugin_ns (per
//                               evaluation) and pagmo_over_plugin = pagmo_ns /
//                               plugin_ns, with the best value each reached.
// Goal: pagmo_over_plugin >= 1 (no slower than pagmo2) in both dimensions.
#include "bench_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/rng.hpp>

#include <benchmark/benchmark.h>

#if defined(NOISEBENCH_BENCH_PAGMO)
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#endif

#include <cmath>
#include <cstdint>
#include <ctime>
#include <memory>
#include <string>
#include <utility>

namespace {

constexpr std::uint64_t kSeed = 2009;
constexpr double kLower = -5.12, kUpper = 5.12;

/// Default lambda = 4 + floor(3 ln n).
int default_lambda(int n) { return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n)))); }

/// Generations run per measurement: enough for a long run on the sphere,
/// short of the numerical floor of either code.
int generations(int n) { return n <= 30 ? 1000 : 1200; }

using noisebench::bench::registry;

/// One run of the plugin with `budget` evaluations; returns the best value
/// it observed (its believed value with "recommend": "best").
class PluginRun {
 public:
  PluginRun(int n, std::int64_t budget)
      : problem_(registry().make_problem("sphere", {{"dimension", n}, {"lower", kLower}, {"upper", kUpper}})),
        optimizer_(registry().make_optimizer("cmaes_native", {{"tol_x", 0.0}, {"recommend", "best"}})),
        info_(problem_->info()),
        budget_(budget) {}

  double operator()() {
    noisebench::Rng init(kSeed), algorithm(kSeed + 1), problem_rng(kSeed + 2), noise_rng(kSeed + 3);
    noisebench::BudgetedObjective objective(*problem_, info_, noise_, budget_, problem_rng, noise_rng);
    noisebench::NullObserver observer;
    noisebench::RunContext ctx{init, algorithm, observer};
    return optimizer_->run(objective, ctx).believed;
  }
  std::int64_t budget() const noexcept { return budget_; }

 private:
  std::unique_ptr<noisebench::Problem> problem_;
  std::unique_ptr<noisebench::Optimizer> optimizer_;
  noisebench::ProblemInfo info_;
  noisebench::NoiseStack noise_;  // noise-free: the cost measured is the optimizer's
  std::int64_t budget_;
};

std::int64_t plugin_budget(int n) { return static_cast<std::int64_t>(default_lambda(n)) * (generations(n) + 1); }

void report_per_eval(benchmark::State& state, double evals_per_iteration) {
  state.SetItemsProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * evals_per_iteration));
  state.counters["per_eval"] = benchmark::Counter(
      evals_per_iteration, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void bm_plugin(benchmark::State& state, int n) {
  try {
    PluginRun run(n, plugin_budget(n));
    double best = 0.0;
    for (auto _ : state) {
      best = run();
      benchmark::DoNotOptimize(best);
    }
    report_per_eval(state, static_cast<double>(run.budget()));
    state.counters["best"] = best;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

/// CPU time of this thread: unlike wall time it does not count the time the
/// machine spends on other work, which matters on a shared build host.
using noisebench::bench::thread_seconds;

#if defined(NOISEBENCH_BENCH_PAGMO)
/// Sphere-n as a pagmo user-defined problem.
struct PagmoSphere {
  unsigned n = 30;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double f = 0.0;
    for (const double xi : x) f += xi * xi;
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, kLower), pagmo::vector_double(n, kUpper)};
  }
};

/// One run of pagmo2's CMA-ES; returns the fevals its problem counted and
/// stores the best value found.
std::uint64_t pagmo_run(int n, double& best) {
  const pagmo::algorithm algorithm{pagmo::cmaes(static_cast<unsigned>(generations(n)), -1, -1, -1, -1, 0.3, 0.0, 0.0,
                                                false, false, static_cast<unsigned>(kSeed))};
  pagmo::population pop{pagmo::problem{PagmoSphere{static_cast<unsigned>(n)}},
                        static_cast<pagmo::population::size_type>(default_lambda(n)), static_cast<unsigned>(kSeed)};
  pop = algorithm.evolve(pop);
  best = pop.champion_f()[0];
  return pop.get_problem().get_fevals();
}

/// pagmo2's runs are what Google Benchmark times; between them the plugin
/// runs once with the same number of evaluations, the clock paused, so that
/// both are timed in thread CPU time under the same conditions.
void bm_pagmo(benchmark::State& state, int n) {
  try {
    double pagmo_s = 0, plugin_s = 0, best = 0, plugin_best = 0;
    std::uint64_t evals = 0;
    std::int64_t plugin_evals = 0;
    std::unique_ptr<PluginRun> run;
    for (auto _ : state) {
      const double t0 = thread_seconds();
      const std::uint64_t e = pagmo_run(n, best);
      const double t1 = thread_seconds();
      evals += e;
      benchmark::DoNotOptimize(best);
      state.PauseTiming();
      if (!run) run = std::make_unique<PluginRun>(n, static_cast<std::int64_t>(e));
      const double t2 = thread_seconds();
      plugin_best = (*run)();
      plugin_s += thread_seconds() - t2;
      plugin_evals += run->budget();
      state.ResumeTiming();
      pagmo_s += t1 - t0;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(evals));
    state.counters["per_eval"] =
        benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    const double pagmo_ns = pagmo_s / static_cast<double>(evals) * 1e9;
    const double plugin_ns = plugin_s / static_cast<double>(plugin_evals) * 1e9;
    state.counters["pagmo_ns"] = pagmo_ns;
    state.counters["plugin_ns"] = plugin_ns;
    state.counters["pagmo_over_plugin"] = pagmo_ns / plugin_ns;
    state.counters["pagmo_best"] = best;
    state.counters["plugin_best"] = plugin_best;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
  for (const int n : {30, 100}) {
    const std::string family = "cmaes/sphere/d:" + std::to_string(n);
    benchmark::RegisterBenchmark((family + "/plugin").c_str(), [n](benchmark::State& s) {
      bm_plugin(s, n);
    })->Unit(benchmark::kMillisecond);
#if defined(NOISEBENCH_BENCH_PAGMO)
    benchmark::RegisterBenchmark((family + "/pagmo2").c_str(), [n](benchmark::State& s) { bm_pagmo(s, n); })
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0);
#endif
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
