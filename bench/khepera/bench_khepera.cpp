// Timing of the Khepera task: one evaluation (a 240-step episode) per
// scenario, through the problem class and through the simulator alone.
//
//   khepera/scenario:1            one robot, a random 22-weight controller
//   khepera/scenario:2            learner + Braitenberg obstacle (only the learner scored)
//   khepera/scenario:3/robots:R   one episode of R candidates (R evaluations)
//   khepera/sim/<controller>      Simulator::run_episode alone, one robot
//   khepera/sensor:enki           scenario 1 with the Enki-like sensor model
//   khepera/scenario:1/motor:instant  scenario 1 with the wheels of earlier releases
//   khepera/scenario:1/vs_previous    the current simulator against the simulator
//                                 of earlier releases (previous/, built into this
//                                 program), one scenario-1 episode of the same
//                                 random controller each, alternately, timed in
//                                 thread CPU time (fair on a busy machine);
//                                 counters current_us, previous_us (per episode)
//                                 and ratio = current / previous
//
// Candidates cycle through 64 fixed draws from the initialisation box
// [-20, 20]^22, the mix an optimizer evaluates in its first iterations.
// The `per_eval` counter is the time per scored evaluation (scenario 3
// scores R candidates per episode). Goal (docs/khepera.md): a scenario-1
// evaluation in at most 24 us.
#include "bench_support.hpp"

#include <noisebench/khepera/previous/simulator.hpp>
#include <noisebench/khepera/problem.hpp>
#include <noisebench/khepera/simulator.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <ctime>
#include <memory>
#include <string>

namespace nk = noisebench::khepera;

namespace {

constexpr Eigen::Index kPool = 64;

Eigen::MatrixXd candidate_pool(std::uint64_t seed) {
  noisebench::Rng rng(seed);
  Eigen::MatrixXd x(22, kPool);
  for (Eigen::Index j = 0; j < kPool; ++j) {
    for (Eigen::Index i = 0; i < 22; ++i) x(i, j) = rng.uniform(-20.0, 20.0);
  }
  return x;
}

void per_eval_counter(benchmark::State& state, double evaluations) {
  state.counters["per_eval"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
}

// One problem evaluation of `batch` candidates per iteration.
void problem_benchmark(benchmark::State& state, nlohmann::json params, Eigen::Index batch) {
  std::unique_ptr<nk::Khepera> problem;
  try {
    problem = std::make_unique<nk::Khepera>(params);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const Eigen::MatrixXd pool = candidate_pool(2005);
  Eigen::VectorXd out(batch);
  noisebench::Rng rng(1);
  Eigen::Index next = 0;
  double evaluations = 0;
  for (auto _ : state) {
    problem->evaluate(pool.middleCols(next, batch), out, rng);
    benchmark::DoNotOptimize(out.data());
    next = (next + batch) % (kPool - batch + 1);
    evaluations += static_cast<double>(batch);
  }
  per_eval_counter(state, evaluations);
}

// Simulator::run_episode for one robot driven by `make()`'s controller.
template <class Make>
void simulator_benchmark(benchmark::State& state, Make make) {
  nk::Simulator sim(nk::SimConfig{}, 1);
  auto controller = make();
  nk::Controller* drivers[] = {controller.get()};
  std::array<nk::FitnessTerms, 1> terms;
  noisebench::Rng rng(1);
  double evaluations = 0;
  for (auto _ : state) {
    sim.run_episode(drivers, 240, rng, terms);
    benchmark::DoNotOptimize(terms[0].fitness);
    evaluations += 1;
  }
  per_eval_counter(state, evaluations);
}

using noisebench::bench::thread_seconds;

// Scenario-1 episodes of the same candidates in the current simulator (its
// default motor model) and in the previous one, in alternating blocks.
void versus_previous(benchmark::State& state) {
  constexpr int kBlock = 16;
  nk::Simulator current(nk::SimConfig{}, 1);
  nk::previous::Simulator previous(nk::previous::SimConfig{}, 1);
  const Eigen::MatrixXd pool = candidate_pool(2005);
  nk::NeuralController net;
  nk::Controller* drivers[] = {&net};
  std::array<nk::FitnessTerms, 1> fa;
  std::array<nk::previous::FitnessTerms, 1> fb;
  noisebench::Rng ra(1), rb(1);
  double t_current = 0, t_previous = 0;
  std::int64_t episodes = 0;
  Eigen::Index next = 0;
  for (auto _ : state) {
    double t0 = thread_seconds();
    for (int k = 0; k < kBlock; ++k) {
      net.set_weights(pool.col((next + k) % kPool).data());
      current.run_episode(drivers, 240, ra, fa);
      benchmark::DoNotOptimize(fa[0].fitness);
    }
    double t1 = thread_seconds();
    for (int k = 0; k < kBlock; ++k) {
      net.set_weights(pool.col((next + k) % kPool).data());
      previous.run_episode(drivers, 240, rb, fb);
      benchmark::DoNotOptimize(fb[0].fitness);
    }
    const double t2 = thread_seconds();
    t_current += t1 - t0;
    t_previous += t2 - t1;
    episodes += kBlock;
    next = (next + kBlock) % kPool;
  }
  state.counters["current_us"] = 1e6 * t_current / static_cast<double>(episodes);
  state.counters["previous_us"] = 1e6 * t_previous / static_cast<double>(episodes);
  state.counters["ratio"] = t_current / t_previous;
  state.SetItemsProcessed(2 * episodes);
}

void register_all() {
  benchmark::RegisterBenchmark("khepera/scenario:1", problem_benchmark, nlohmann::json{{"scenario", 1}}, 1);
  benchmark::RegisterBenchmark("khepera/scenario:1/motor:instant", problem_benchmark,
                               nlohmann::json{{"scenario", 1}, {"motor_model", "instant"}}, 1);
  benchmark::RegisterBenchmark("khepera/scenario:1/vs_previous", versus_previous);
  benchmark::RegisterBenchmark("khepera/scenario:2", problem_benchmark, nlohmann::json{{"scenario", 2}}, 1);
  for (int robots : {2, 4, 8}) {
    benchmark::RegisterBenchmark(("khepera/scenario:3/robots:" + std::to_string(robots)).c_str(), problem_benchmark,
                                 nlohmann::json{{"scenario", 3}, {"robots", robots}}, robots);
  }
  benchmark::RegisterBenchmark("khepera/sensor:enki", problem_benchmark,
                               nlohmann::json{{"scenario", 1}, {"sensor_model", "enki"}}, 1);
  benchmark::RegisterBenchmark("khepera/sim/braitenberg", [](benchmark::State& state) {
    simulator_benchmark(state, [] { return std::make_unique<nk::BraitenbergController>(); });
  });
  benchmark::RegisterBenchmark("khepera/sim/spin", [](benchmark::State& state) {
    simulator_benchmark(state, [] { return std::make_unique<nk::ConstantController>(1.0, -1.0); });
  });
  benchmark::RegisterBenchmark("khepera/sim/straight", [](benchmark::State& state) {
    simulator_benchmark(state, [] { return std::make_unique<nk::ConstantController>(1.0, 1.0); });
  });
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
