// Cost per evaluation of the GA family through the real plugin boundary:
// the functions plugin's sphere, an empty noise stack and core's
// BudgetedObjective, as the runner drives them. `objective/...` times the
// same number of evaluations in batches of P without any optimizer, so the
// difference is the GA's own cost (selection, variation, survival).
//
//   bench_ga --benchmark_filter='ga/sphere'
#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <exception>
#include <memory>
#include <string>

namespace {

constexpr int kDimension = 30;
constexpr int kPopulation = 20;
constexpr std::int64_t kBudget = 8000;

void per_evaluation(benchmark::State& state, std::int64_t evaluations) {
  state.SetItemsProcessed(state.iterations() * evaluations);
  state.counters["time_per_eval"] = benchmark::Counter(static_cast<double>(state.iterations() * evaluations),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void bench_optimizer(benchmark::State& state, const noisebench::Registry* registry, const std::string& optimizer) {
  std::unique_ptr<noisebench::Problem> problem;
  std::unique_ptr<noisebench::Optimizer> opt;
  try {
    problem = registry->make_problem("sphere", {{"dimension", kDimension}});
    opt = registry->make_optimizer(optimizer, {{"population_size", kPopulation}});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const noisebench::ProblemInfo info = problem->info();
  noisebench::NoiseStack noise;
  noisebench::NullObserver observer;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    noisebench::Rng init(noisebench::stream_seed(seed, noisebench::Purpose::initialisation));
    noisebench::Rng algorithm(noisebench::stream_seed(seed, noisebench::Purpose::algorithm));
    noisebench::Rng problem_rng(noisebench::stream_seed(seed, noisebench::Purpose::problem));
    noisebench::Rng noise_rng(noisebench::stream_seed(seed, noisebench::Purpose::noise));
    noisebench::BudgetedObjective objective(*problem, info, noise, kBudget, problem_rng, noise_rng);
    noisebench::RunContext ctx{init, algorithm, observer};
    const noisebench::OptimizerResult r = opt->run(objective, ctx);
    benchmark::DoNotOptimize(r.believed);
    if (objective.used() != kBudget) {
      state.SkipWithError("the run did not spend its budget");
      return;
    }
    ++seed;
  }
  per_evaluation(state, kBudget);
}

void bench_objective_only(benchmark::State& state, const noisebench::Registry* registry) {
  std::unique_ptr<noisebench::Problem> problem;
  try {
    problem = registry->make_problem("sphere", {{"dimension", kDimension}});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const noisebench::ProblemInfo info = problem->info();
  noisebench::NoiseStack noise;
  noisebench::Rng fill(7);
  Eigen::MatrixXd x(kDimension, kPopulation);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = fill.uniform(-5.12, 5.12);
  Eigen::VectorXd f(kPopulation);
  for (auto _ : state) {
    noisebench::Rng problem_rng(1), noise_rng(2);
    noisebench::BudgetedObjective objective(*problem, info, noise, kBudget, problem_rng, noise_rng);
    while (!objective.stopped()) objective.evaluate(x, f);
    benchmark::DoNotOptimize(f.data());
  }
  per_evaluation(state, kBudget);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  static noisebench::Registry registry;
  std::string load_error;
  try {
    registry.load_directory(NOISEBENCH_BENCH_PLUGIN_DIR);
  } catch (const std::exception& e) {
    load_error = e.what();
  }
  const auto guarded = [&load_error](auto body) {
    return [load_error, body](benchmark::State& state) {
      if (!load_error.empty()) {
        state.SkipWithError(load_error.c_str());
        return;
      }
      body(state);
    };
  };
  const std::string d = "/sphere/d:" + std::to_string(kDimension);
  benchmark::RegisterBenchmark(("ga" + d).c_str(),
                               guarded([](benchmark::State& s) { bench_optimizer(s, &registry, "ga"); }))
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("ga_min" + d).c_str(),
                               guarded([](benchmark::State& s) { bench_optimizer(s, &registry, "ga_min"); }))
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("objective" + d).c_str(),
                               guarded([](benchmark::State& s) { bench_objective_only(s, &registry); }))
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
