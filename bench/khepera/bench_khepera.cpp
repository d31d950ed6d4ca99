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
//   khepera/scenario:1/lanes:<isa>/vs_previous   the same for the lanes engine
//                                 (lanes.hpp) with instruction set sse2, avx2,
//                                 avx512 or best: 64 episodes per batch against 64
//                                 episodes of the previous simulator;
//                                 counters lanes_us, previous_us and ratio
//   khepera/scenario:S/engine:lanes   the problem on the lanes engine, batches
//                                 of 60 (the reproduction's swarm and population)
//
// Candidates cycle through 64 fixed draws from the initialisation box
// [-20, 20]^22, the mix an optimizer evaluates in its first iterations.
// The `per_eval` counter is the time per scored evaluation (scenario 3
// scores R candidates per episode). Goal (docs/khepera.md): a scenario-1
// evaluation in at most 24 us.
#include "bench_support.hpp"

#include <noisebench/khepera/lanes.hpp>
#include <noisebench/khepera/previous/simulator.hpp>
#include <noisebench/khepera/problem.hpp>
#include <noisebench/khepera/simulator.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <ctime>
#include <memory>
#include <string>
#include <utility>
#include <vector>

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

// Batches of scenario-1 episodes on the lanes engine against as many
// episodes of the previous simulator, alternately.
void lanes_versus_previous(benchmark::State& state, nk::LaneIsa isa) {
  if (!nk::LaneSimulator::available(isa)) {
    state.SkipWithError("this processor does not run that instruction set");
    return;
  }
  nk::LaneSimulator lanes(nk::SimConfig{}, 1);
  lanes.use(isa);
  nk::previous::Simulator previous(nk::previous::SimConfig{}, 1);
  const Eigen::MatrixXd pool = candidate_pool(2005);
  std::vector<nk::LaneDriver> drivers;
  for (Eigen::Index c = 0; c < kPool; ++c) drivers.push_back(nk::LaneDriver::network(pool.col(c).data()));
  std::vector<std::uint64_t> seeds(kPool);
  std::vector<nk::FitnessTerms> out(kPool);
  nk::NeuralController net;
  nk::Controller* previous_drivers[] = {&net};
  std::array<nk::previous::FitnessTerms, 1> fb;
  noisebench::Rng ra(1), rb(1);
  double t_lanes = 0, t_previous = 0;
  std::int64_t episodes = 0;
  for (auto _ : state) {
    for (auto& s : seeds) s = ra.next_u64();
    const double t0 = thread_seconds();
    lanes.run(drivers, seeds, 240, 0.5, out);
    benchmark::DoNotOptimize(out.data());
    const double t1 = thread_seconds();
    for (Eigen::Index c = 0; c < kPool; ++c) {
      net.set_weights(pool.col(c).data());
      previous.run_episode(previous_drivers, 240, rb, fb);
      benchmark::DoNotOptimize(fb[0].fitness);
    }
    const double t2 = thread_seconds();
    t_lanes += t1 - t0;
    t_previous += t2 - t1;
    episodes += kPool;
  }
  state.counters["lanes_us"] = 1e6 * t_lanes / static_cast<double>(episodes);
  state.counters["previous_us"] = 1e6 * t_previous / static_cast<double>(episodes);
  state.counters["ratio"] = t_lanes / t_previous;
  state.SetLabel(nk::LaneSimulator::name(isa));
  state.SetItemsProcessed(2 * episodes);
}

void register_all() {
  benchmark::RegisterBenchmark("khepera/scenario:1", problem_benchmark, nlohmann::json{{"scenario", 1}}, 1);
  benchmark::RegisterBenchmark("khepera/scenario:1/motor:instant", problem_benchmark,
                               nlohmann::json{{"scenario", 1}, {"motor_model", "instant"}}, 1);
  benchmark::RegisterBenchmark("khepera/scenario:1/vs_previous", versus_previous);
  for (const auto& [name, isa] : {std::pair{"sse2", nk::LaneIsa::sse2}, std::pair{"avx2", nk::LaneIsa::avx2},
                                  std::pair{"avx512", nk::LaneIsa::avx512}, std::pair{"best", nk::LaneIsa::best}}) {
    benchmark::RegisterBenchmark((std::string("khepera/scenario:1/lanes:") + name + "/vs_previous").c_str(),
                                 lanes_versus_previous, isa);
  }
  benchmark::RegisterBenchmark("khepera/scenario:2", problem_benchmark, nlohmann::json{{"scenario", 2}}, 1);
  for (int scenario : {1, 2, 3}) {
    benchmark::RegisterBenchmark(("khepera/scenario:" + std::to_string(scenario) + "/engine:lanes").c_str(),
                                 problem_benchmark, nlohmann::json{{"scenario", scenario}, {"engine", "lanes"}}, 60);
  }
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
