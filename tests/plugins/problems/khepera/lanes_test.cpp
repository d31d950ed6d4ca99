// Tests of the lanes engine (lanes.hpp): its episodes follow the same
// fitness distributions as Simulator's for fixed controllers in every
// scenario and motor model; an episode's result depends on its seed and
// controllers only (not the batch, the lane or the instruction set); and the
// `khepera` problem's `engine: "lanes"` refuses what it cannot run.
#include <noisebench/error.hpp>
#include <noisebench/khepera/lanes.hpp>
#include <noisebench/khepera/problem.hpp>
#include <noisebench/khepera/simulator.hpp>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

namespace nk = noisebench::khepera;

namespace {

using Weights = std::array<double, nk::NeuralController::kWeightCount>;

// Networks drawn once from the initialisation box [-20, 20]^22, and a hand-made
// obstacle avoider (what the left sensors see speeds up the left wheel and
// slows the right one, and the other way round: it turns away).
std::vector<Weights> networks() {
  std::vector<Weights> out;
  noisebench::Rng rng(7);
  for (int k = 0; k < 3; ++k) {
    Weights w{};
    for (double& v : w) v = rng.uniform(-20.0, 20.0);
    out.push_back(w);
  }
  Weights avoider{};
  const std::array<double, 8> left{4, 6, 8, -8, -6, -4, 0, 0};
  const std::array<double, 8> right{-4, -6, -8, 8, 6, 4, 0, 0};
  for (std::size_t j = 0; j < 8; ++j) {
    avoider[j] = left[j];
    avoider[11 + j] = right[j];
  }
  avoider[8] = 3.0;  // bias: forward at about 0.9 v_max with nothing in sight
  avoider[19] = 3.0;
  out.push_back(avoider);
  // Full speed ahead whatever it sees: it ends up pressed against a wall, where
  // its readings are near 1 and their clamped noise decides the proximity term.
  Weights pusher{};
  pusher[8] = 10.0;
  pusher[19] = 10.0;
  out.push_back(pusher);
  return out;
}

struct Sample {
  std::vector<double> fitness, speed, turn, proximity;
  void add(const nk::FitnessTerms& f) {
    fitness.push_back(f.fitness);
    speed.push_back(f.speed);
    turn.push_back(f.turn);
    proximity.push_back(f.proximity);
  }
};

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return s / (v.size() - 1);
}

// Two-sample Kolmogorov-Smirnov statistic.
double ks(std::vector<double> a, std::vector<double> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::size_t i = 0, j = 0;
  double d = 0.0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] <= x) ++i;
    while (j < b.size() && b[j] <= x) ++j;
    d = std::max(d, std::abs(static_cast<double>(i) / a.size() - static_cast<double>(j) / b.size()));
  }
  return d;
}

// `episodes` episodes of robot 0 driven by `learner` (null: the Braitenberg
// vehicle) with the others driven by `others`, on each engine.
Sample exact_sample(const nk::SimConfig& config, std::size_t robots, const Weights* learner, const Weights* others,
                    int episodes, std::uint64_t seed) {
  nk::Simulator sim(config, robots);
  std::vector<nk::NeuralController> nets(robots);
  std::vector<nk::BraitenbergController> vehicles(robots);
  std::vector<nk::Controller*> drivers(robots);
  for (std::size_t i = 0; i < robots; ++i) {
    const Weights* w = i == 0 ? learner : others;
    if (w != nullptr) {
      nets[i].set_weights(w->data());
      drivers[i] = &nets[i];
    } else {
      drivers[i] = &vehicles[i];
    }
  }
  std::vector<nk::FitnessTerms> terms(robots);
  noisebench::Rng rng(seed);
  Sample s;
  for (int e = 0; e < episodes; ++e) {
    sim.run_episode(drivers, 240, rng, terms);
    s.add(terms[0]);
  }
  return s;
}

Sample lanes_sample(const nk::SimConfig& config, std::size_t robots, const Weights* learner, const Weights* others,
                    int episodes, std::uint64_t seed) {
  nk::LaneSimulator lanes(config, robots);
  std::vector<nk::LaneDriver> drivers;
  std::vector<std::uint64_t> seeds;
  noisebench::Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    for (std::size_t i = 0; i < robots; ++i) {
      const Weights* w = i == 0 ? learner : others;
      drivers.push_back(w != nullptr ? nk::LaneDriver::network(w->data()) : nk::LaneDriver::braitenberg());
    }
    seeds.push_back(rng.next_u64());
  }
  std::vector<nk::FitnessTerms> out(drivers.size());
  lanes.run(drivers, seeds, 240, 0.5, out);
  Sample s;
  for (int e = 0; e < episodes; ++e) s.add(out[static_cast<std::size_t>(e) * robots]);
  return s;
}

// The two engines agree in distribution: each term's means within 4.5
// standard errors of their difference (plus 0.002 for terms with almost no
// spread) and two-sample Kolmogorov-Smirnov distances below the 0.1 %
// critical value. Fixed seeds: the check is deterministic.
void expect_same_distribution(const Sample& a, const Sample& b, const std::string& what) {
  const auto n = static_cast<double>(a.fitness.size()), m = static_cast<double>(b.fitness.size());
  const double critical = 1.95 * std::sqrt((n + m) / (n * m));
  const std::array<std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>>, 4> terms{
      {{"fitness", {&a.fitness, &b.fitness}},
       {"speed", {&a.speed, &b.speed}},
       {"turn", {&a.turn, &b.turn}},
       {"proximity", {&a.proximity, &b.proximity}}}};
  for (const auto& [name, pair] : terms) {
    const auto& [x, y] = pair;
    const double se = std::sqrt(variance(*x) / n + variance(*y) / m);
    EXPECT_NEAR(mean(*x), mean(*y), 4.5 * se + 0.002) << what << ": mean " << name;
    // Terms that are almost constant (a vehicle's speed) make the KS distance
    // a test of rounding: only spread-out terms are compared that way.
    if (se > 1e-4) {
      EXPECT_LT(ks(*x, *y), critical) << what << ": KS distance of " << name;
    }
  }
}

constexpr int kEpisodes = 1500;

// kEpisodes on each engine, streams seeded with `seed` and seed + 1000, in
// the same distribution; returns the lanes engine's sample.
Sample compare_engines(const nk::SimConfig& config, std::size_t robots, const Weights* learner, const Weights* others,
                       std::uint64_t seed, const std::string& what) {
  const Sample a = exact_sample(config, robots, learner, others, kEpisodes, seed);
  Sample b = lanes_sample(config, robots, learner, others, kEpisodes, seed + 1000);
  expect_same_distribution(a, b, what);
  return b;
}

// The default and configurations that take the other paths of the loop:
// instant motors, the per-step fitness, a square arena with 3 sub-steps, and
// a narrow wheel base whose turns are too large for the short series.
std::vector<nk::SimConfig> other_configs() {
  std::vector<nk::SimConfig> out(5);
  out[1].motor_model = nk::MotorModel::instant;
  out[2].fitness = nk::FitnessVariant::per_step;
  out[3].arena_corner = 0.0;
  out[3].substeps = 3;
  out[4].wheel_base = 0.005;
  return out;
}

// Slot 0: a network; other slots: networks and Braitenberg vehicles by turns
// from episode to episode (as in the last, partly filled episode of a batch).
nk::LaneDriver mixed_driver(const std::vector<Weights>& nets, std::size_t episode, std::size_t slot) {
  if (slot > 0 && (episode + slot) % 2 == 0) return nk::LaneDriver::braitenberg();
  return nk::LaneDriver::network(nets[(episode + slot) % nets.size()].data());
}

}  // namespace

TEST(KheperaLanes, SameFitnessDistributionsAsTheExactEngineAlone) {
  const nk::SimConfig config;
  const auto nets = networks();
  for (std::size_t k = 0; k < nets.size(); ++k) {
    compare_engines(config, 1, &nets[k], nullptr, 11 + k, "scenario 1, network " + std::to_string(k));
  }
  const Sample b = compare_engines(config, 1, nullptr, nullptr, 5, "scenario 1, Braitenberg vehicle");
  // The vehicle does avoid the walls: the engines agree on real behaviour.
  EXPECT_GT(mean(b.fitness), 0.3);
}

TEST(KheperaLanes, SameFitnessDistributionsWithOtherRobots) {
  const nk::SimConfig config;
  const auto nets = networks();
  for (std::size_t k = 0; k < nets.size(); ++k) {
    // Scenario 2: the learner and a Braitenberg vehicle.
    compare_engines(config, 2, &nets[k], nullptr, 21 + k, "scenario 2, network " + std::to_string(k));
  }
  // Four robots with the same network, in a crowded arena.
  compare_engines(config, 4, &nets[3], &nets[3], 31, "four robots, the avoider");
}

TEST(KheperaLanes, SameFitnessDistributionsForTheOtherOptions) {
  const auto nets = networks();
  nk::SimConfig instant;
  instant.motor_model = nk::MotorModel::instant;
  nk::SimConfig per_step;
  per_step.fitness = nk::FitnessVariant::per_step;
  nk::SimConfig square;
  square.arena_corner = 0.0;
  square.substeps = 3;
  nk::SimConfig narrow;  // turns too large for the short series: the lanes' own sine and cosine
  narrow.wheel_base = 0.005;
  const std::array<std::pair<const char*, nk::SimConfig>, 4> configs{
      {{"instant", instant}, {"per_step", per_step}, {"square, 3 sub-steps", square}, {"wheel base 5 mm", narrow}}};
  for (const auto& [name, config] : configs) compare_engines(config, 2, &nets[3], nullptr, 41, name);
}

TEST(KheperaLanes, AnEpisodeDependsOnlyOnItsSeedAndControllers) {
  const auto nets = networks();
  for (const nk::SimConfig& config : other_configs()) {
    for (const std::size_t robots : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
      nk::LaneSimulator lanes(config, robots);
      // 13 episodes with different controllers and seeds, in one batch; in
      // slots after the first, networks and vehicles alternate between lanes.
      std::vector<nk::LaneDriver> drivers;
      std::vector<std::uint64_t> seeds;
      for (std::size_t e = 0; e < 13; ++e) {
        for (std::size_t i = 0; i < robots; ++i) drivers.push_back(mixed_driver(nets, e, i));
        seeds.push_back(1000 + 7 * e);
      }
      std::vector<nk::FitnessTerms> together(drivers.size());
      lanes.run(drivers, seeds, 240, 0.5, together);
      // Each alone, and the batch reversed: the same terms, bit for bit.
      for (std::size_t e = 0; e < 13; ++e) {
        std::vector<nk::FitnessTerms> alone(robots);
        lanes.run(std::span(drivers).subspan(e * robots, robots), std::span(seeds).subspan(e, 1), 240, 0.5, alone);
        EXPECT_EQ(alone[0].fitness, together[e * robots].fitness) << robots << " robots, episode " << e;
        EXPECT_EQ(alone[0].proximity, together[e * robots].proximity) << robots << " robots, episode " << e;
      }
      std::vector<nk::LaneDriver> reversed_drivers;
      std::vector<std::uint64_t> reversed_seeds(seeds.rbegin(), seeds.rend());
      for (std::size_t e = 13; e-- > 0;) {
        for (std::size_t i = 0; i < robots; ++i) reversed_drivers.push_back(drivers[e * robots + i]);
      }
      std::vector<nk::FitnessTerms> reversed(drivers.size());
      lanes.run(reversed_drivers, reversed_seeds, 240, 0.5, reversed);
      for (std::size_t e = 0; e < 13; ++e) {
        EXPECT_EQ(reversed[(12 - e) * robots].fitness, together[e * robots].fitness)
            << robots << " robots, episode " << e;
      }
      // Different seeds give different episodes.
      EXPECT_NE(together[0].fitness, together[3 * robots].fitness);
    }
  }
}

TEST(KheperaLanes, EveryInstructionSetGivesTheSameResults) {
  EXPECT_TRUE(nk::LaneSimulator::available(nk::LaneIsa::sse2));
  std::vector<nk::LaneIsa> wider;
  for (const nk::LaneIsa isa : {nk::LaneIsa::avx2, nk::LaneIsa::avx512}) {
    if (nk::LaneSimulator::available(isa)) wider.push_back(isa);
  }
  if (wider.empty()) GTEST_SKIP() << "this processor runs only the baseline vectors";
  EXPECT_EQ(nk::LaneSimulator::width(nk::LaneIsa::sse2), 4U);
  const auto nets = networks();
  for (const nk::SimConfig& config : other_configs()) {
    for (const std::size_t robots : {std::size_t{1}, std::size_t{2}, std::size_t{4}}) {
      std::vector<nk::LaneDriver> drivers;
      std::vector<std::uint64_t> seeds;
      for (std::size_t e = 0; e < 40; ++e) {
        for (std::size_t i = 0; i < robots; ++i) drivers.push_back(mixed_driver(nets, e, i));
        seeds.push_back(e);
      }
      nk::LaneSimulator lanes(config, robots);
      std::vector<nk::FitnessTerms> sse2(drivers.size());
      lanes.use(nk::LaneIsa::sse2);
      lanes.run(drivers, seeds, 240, 0.5, sse2);
      for (const nk::LaneIsa isa : wider) {
        std::vector<nk::FitnessTerms> other(drivers.size());
        lanes.use(isa);
        lanes.run(drivers, seeds, 240, 0.5, other);
        const std::string what = std::string(nk::LaneSimulator::name(isa)) + ", " + std::to_string(robots) + " robots";
        for (std::size_t k = 0; k < drivers.size(); ++k) {
          EXPECT_EQ(sse2[k].fitness, other[k].fitness) << what << ", result " << k;
          EXPECT_EQ(sse2[k].speed, other[k].speed) << what << ", result " << k;
          EXPECT_EQ(sse2[k].turn, other[k].turn) << what << ", result " << k;
          EXPECT_EQ(sse2[k].proximity, other[k].proximity) << what << ", result " << k;
        }
      }
    }
  }
}

TEST(KheperaLanes, TermsStayInTheirRanges) {
  nk::LaneSimulator lanes(nk::SimConfig{}, 2);
  std::vector<nk::LaneDriver> drivers;
  std::vector<std::uint64_t> seeds;
  noisebench::Rng rng(3);
  std::vector<Weights> weights(200);
  for (std::size_t e = 0; e < weights.size(); ++e) {
    // Wide weights saturate the neurons: full speed, spinning, reversing.
    for (double& v : weights[e]) v = rng.uniform(-200.0, 200.0);
    drivers.push_back(nk::LaneDriver::network(weights[e].data()));
    drivers.push_back(nk::LaneDriver::network(weights[e].data()));
    seeds.push_back(e);
  }
  std::vector<nk::FitnessTerms> out(drivers.size());
  lanes.run(drivers, seeds, 240, 0.5, out);
  for (const nk::FitnessTerms& f : out) {
    EXPECT_GE(f.fitness, 0.0);
    EXPECT_LE(f.fitness, 1.0);
    EXPECT_GE(f.speed, 0.0);
    EXPECT_LE(f.speed, 1.0);
    EXPECT_GE(f.turn, 0.0);
    EXPECT_LE(f.turn, 1.0);
    EXPECT_GE(f.proximity, 0.0);
    EXPECT_LE(f.proximity, 1.0);
  }
  EXPECT_EQ(lanes.episodes(), 200U);
}

TEST(KheperaLanes, WeightsBeyondTheFloatRangeGiveFiniteTerms) {
  // Finite doubles a float cannot hold, and sums that overflow: the weights
  // saturate, a NaN command stops the wheel, and the terms stay in range.
  std::vector<Weights> weights(24);
  noisebench::Rng rng(9);
  for (Weights& w : weights) {
    for (double& v : w) v = rng.uniform(-1.0, 1.0) * (rng.bernoulli(0.5) ? 1e39 : 3e38);
  }
  nk::SimConfig instant;
  instant.motor_model = nk::MotorModel::instant;
  for (const nk::SimConfig& config : {nk::SimConfig{}, instant}) {
    nk::LaneSimulator lanes(config, 1);
    std::vector<nk::LaneDriver> drivers;
    std::vector<std::uint64_t> seeds;
    for (std::size_t e = 0; e < weights.size(); ++e) {
      drivers.push_back(nk::LaneDriver::network(weights[e].data()));
      seeds.push_back(e);
    }
    std::vector<nk::FitnessTerms> out(drivers.size());
    lanes.run(drivers, seeds, 240, 0.5, out);
    for (const nk::FitnessTerms& f : out) {
      EXPECT_TRUE(std::isfinite(f.fitness));
      EXPECT_GE(f.fitness, 0.0);
      EXPECT_LE(f.fitness, 1.0);
      EXPECT_LE(f.speed, 1.0);
    }
  }
}

TEST(KheperaLanes, TheProblemsLanesEngineScoresLikeTheExactOne) {
  // A batch of 60 copies of the avoider, evaluated 25 times on each engine:
  // the same mean fitness within 4.5 standard errors, in every scenario.
  const Weights avoider = networks()[3];
  Eigen::MatrixXd x(22, 60);
  for (Eigen::Index c = 0; c < x.cols(); ++c) x.col(c) = Eigen::Map<const Eigen::VectorXd>(avoider.data(), 22);
  for (const int scenario : {1, 2, 3}) {
    std::vector<double> values[2];
    for (int engine = 0; engine < 2; ++engine) {
      nk::Khepera problem({{"scenario", scenario}, {"engine", engine == 0 ? "exact" : "lanes"}});
      noisebench::Rng rng(55);
      Eigen::VectorXd out(60);
      for (int r = 0; r < 25; ++r) {
        problem.evaluate(x, out, rng);
        values[engine].insert(values[engine].end(), out.data(), out.data() + out.size());
      }
      EXPECT_EQ(problem.episodes(), scenario == 3 ? 25U * 30U : 25U * 60U);
    }
    const double se = std::sqrt(variance(values[0]) / values[0].size() + variance(values[1]) / values[1].size());
    EXPECT_NEAR(mean(values[0]), mean(values[1]), 4.5 * se) << "scenario " << scenario;
    // The same stream gives the same values again.
    nk::Khepera again({{"scenario", scenario}, {"engine", "lanes"}});
    noisebench::Rng rng(55);
    Eigen::VectorXd out(60);
    again.evaluate(x, out, rng);
    EXPECT_EQ(std::vector<double>(out.data(), out.data() + 60),
              std::vector<double>(values[1].begin(), values[1].begin() + 60));
  }
}

TEST(KheperaLanes, TheProblemRefusesWhatTheLanesEngineCannotRun) {
  const auto message = [](const nlohmann::json& params) {
    try {
      nk::Khepera problem(params);
    } catch (const noisebench::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{"engine", "lanes"}, {"sensor_model", "enki"}}),
            "khepera: sensor_model must be \"linear\" with engine \"lanes\", got \"enki\"");
  EXPECT_EQ(message({{"engine", "lanes"}, {"scenario", "swarm"}}),
            "khepera: engine must be \"exact\" in scenario swarm (contacts need Simulator), got \"lanes\"");
  EXPECT_NE(message({{"engine", "lane"}}).find("did you mean 'lanes'?"), std::string::npos)
      << message({{"engine", "lane"}});
  nk::SimConfig enki;
  enki.sensor_model = nk::SensorModel::enki;
  EXPECT_THROW(nk::LaneSimulator(enki, 1), std::invalid_argument);
}

TEST(KheperaLanes, TheEnvironmentChoosesTheInstructionSet) {
  const auto config_error = [](const char* value) {
    setenv("NOISEBENCH_LANES_ISA", value, 1);
    std::string message = "accepted";
    try {
      nk::Khepera problem(nlohmann::json{{"engine", "lanes"}});
    } catch (const noisebench::ConfigError& e) {
      message = e.what();
    }
    unsetenv("NOISEBENCH_LANES_ISA");
    return message;
  };
  EXPECT_EQ(config_error("sse3"), "khepera: NOISEBENCH_LANES_ISA must be best, sse2, avx2 or avx512, got 'sse3'");
  EXPECT_EQ(config_error("sse2"), "accepted");
  EXPECT_EQ(config_error(""), "accepted");
  if (!nk::LaneSimulator::available(nk::LaneIsa::avx512)) {
    EXPECT_EQ(config_error("avx512"), "khepera: NOISEBENCH_LANES_ISA: this processor does not run avx512");
  }
  // The same values whichever set the environment picks.
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(22, 20) * 20.0;
  std::vector<std::vector<double>> values;
  for (const char* isa : {"sse2", "best"}) {
    setenv("NOISEBENCH_LANES_ISA", isa, 1);
    nk::Khepera problem({{"engine", "lanes"}, {"scenario", 2}});
    unsetenv("NOISEBENCH_LANES_ISA");
    noisebench::Rng rng(4);
    Eigen::VectorXd out(20);
    problem.evaluate(x, out, rng);
    values.emplace_back(out.data(), out.data() + out.size());
  }
  EXPECT_EQ(values[0], values[1]);
}
