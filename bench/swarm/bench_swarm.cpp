// Timing of the Khepera swarm scenario (docs/swarm-learning.md): what the
// contact graph costs on top of the same episodes in scenario 3, and what a
// scored evaluation costs as more robots share the arena.
//
//   swarm/robots:N/vs_scenario3   one batch of 16 candidates (16 / N episodes
//                                 of N robots) in scenario "swarm" and in
//                                 scenario 3, alternately, timed in thread CPU
//                                 time (fair on a busy machine); counters
//                                 swarm_us, scenario3_us (per batch) and
//                                 ratio = swarm / scenario3
//   swarm/robots:N/comm_at:end    the swarm batch with contacts checked at the
//                                 last pose only; counter per_eval
//
// Candidates cycle through 64 fixed draws from the initialisation box
// [-20, 20]^22. Goal: the graph adds little to an episode (ratio near 1).
#include "bench_support.hpp"

#include <noisebench/khepera/problem.hpp>

#include <benchmark/benchmark.h>

#include <ctime>
#include <string>

namespace nk = noisebench::khepera;

namespace {

constexpr Eigen::Index kPool = 64;
constexpr Eigen::Index kBatch = 16;

Eigen::MatrixXd candidate_pool(std::uint64_t seed) {
  noisebench::Rng rng(seed);
  Eigen::MatrixXd x(22, kPool);
  for (Eigen::Index j = 0; j < kPool; ++j) {
    for (Eigen::Index i = 0; i < 22; ++i) x(i, j) = rng.uniform(-20.0, 20.0);
  }
  return x;
}

using noisebench::bench::thread_seconds;

void versus_scenario3(benchmark::State& state, int robots) {
  nk::Khepera swarm({{"scenario", "swarm"}, {"robots", robots}, {"comm_range", 0.2}});
  nk::Khepera plain({{"scenario", 3}, {"robots", robots}});
  const Eigen::MatrixXd pool = candidate_pool(2005);
  Eigen::VectorXd out(kBatch);
  noisebench::NeighbourhoodGraph graph;
  noisebench::Rng rng_a(1), rng_b(1);
  Eigen::Index next = 0;
  double t_swarm = 0, t_plain = 0, batches = 0;
  for (auto _ : state) {
    const auto x = pool.middleCols(next, kBatch);
    double t0 = thread_seconds();
    swarm.evaluate(x, out, rng_a);
    swarm.neighbourhood(graph);
    benchmark::DoNotOptimize(graph.size());
    double t1 = thread_seconds();
    plain.evaluate(x, out, rng_b);
    benchmark::DoNotOptimize(out.data());
    double t2 = thread_seconds();
    t_swarm += t1 - t0;
    t_plain += t2 - t1;
    batches += 1;
    next = (next + kBatch) % (kPool - kBatch + 1);
  }
  state.counters["swarm_us"] = 1e6 * t_swarm / batches;
  state.counters["scenario3_us"] = 1e6 * t_plain / batches;
  state.counters["ratio"] = t_swarm / t_plain;
  state.counters["per_eval_us"] = 1e6 * t_swarm / (batches * kBatch);
}

void comm_at_end(benchmark::State& state, int robots) {
  nk::Khepera swarm({{"scenario", "swarm"}, {"robots", robots}, {"comm_at", "end"}});
  const Eigen::MatrixXd pool = candidate_pool(2005);
  Eigen::VectorXd out(kBatch);
  noisebench::Rng rng(1);
  Eigen::Index next = 0;
  double evaluations = 0;
  for (auto _ : state) {
    swarm.evaluate(pool.middleCols(next, kBatch), out, rng);
    benchmark::DoNotOptimize(out.data());
    next = (next + kBatch) % (kPool - kBatch + 1);
    evaluations += kBatch;
  }
  state.counters["per_eval"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  for (int robots : {2, 4, 8, 16}) {
    const std::string base = "swarm/robots:" + std::to_string(robots);
    benchmark::RegisterBenchmark((base + "/vs_scenario3").c_str(), versus_scenario3, robots);
    benchmark::RegisterBenchmark((base + "/comm_at:end").c_str(), comm_at_end, robots);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
