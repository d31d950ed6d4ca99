// Tests of the `khepera` problem: parameters, scenarios, determinism,
// trajectory recording, and the plugin through the real loader.
#include <noisebench/khepera/problem.hpp>

#include <noisebench/error.hpp>
#include <noisebench/loader.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace nk = noisebench::khepera;
using nlohmann::json;

namespace {

Eigen::MatrixXd random_candidates(Eigen::Index n, std::uint64_t seed) {
  noisebench::Rng rng(seed);
  Eigen::MatrixXd x(22, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < 22; ++i) x(i, j) = rng.uniform(-20.0, 20.0);
  }
  return x;
}

Eigen::VectorXd evaluate(nk::Khepera& p, const Eigen::MatrixXd& x, std::uint64_t seed) {
  noisebench::Rng rng(seed);
  Eigen::VectorXd out(x.cols());
  p.evaluate(x, out, rng);
  return out;
}

// The message of the ParameterError that building with `params` throws.
std::string rejection(const json& params) {
  try {
    nk::Khepera p(params);
  } catch (const noisebench::ParameterError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(KheperaProblem, Info) {
  nk::Khepera p(json::object());
  const noisebench::ProblemInfo info = p.info();
  EXPECT_EQ(info.dimension, 22);
  EXPECT_EQ(info.sense, noisebench::Sense::maximize);
  EXPECT_FALSE(info.bounds.has_value());
  ASSERT_TRUE(info.init_box.has_value());
  EXPECT_EQ(info.init_box->size(), 22);
  EXPECT_EQ(info.init_box->lower.minCoeff(), -20.0);
  EXPECT_EQ(info.init_box->upper.maxCoeff(), 20.0);
  EXPECT_TRUE(info.stochastic);
  EXPECT_FALSE(info.has_true_value);
  Eigen::VectorXd out(1);
  EXPECT_THROW(p.evaluate_true(random_candidates(1, 1), out), noisebench::EvaluationError);
}

TEST(KheperaProblem, SameSeedSameValuesInEveryVariant) {
  const Eigen::MatrixXd x = random_candidates(5, 3);
  for (int scenario : {1, 2, 3}) {
    for (const char* model : {"linear", "enki"}) {
      for (const char* fitness : {"episode", "per_step"}) {
        const json params{{"scenario", scenario}, {"sensor_model", model}, {"fitness", fitness}, {"robots", 3}};
        nk::Khepera a(params), b(params);
        const Eigen::VectorXd va = evaluate(a, x, 77);
        const Eigen::VectorXd vb = evaluate(b, x, 77);
        // Bit-identical, not merely close.
        for (Eigen::Index c = 0; c < x.cols(); ++c) {
          EXPECT_EQ(va[c], vb[c]) << params.dump();
          EXPECT_GE(va[c], 0.0);
          EXPECT_LE(va[c], 1.0);
        }
        // Another seed gives other values: the problem really is noisy.
        EXPECT_NE(evaluate(a, x, 78), va) << params.dump();
      }
    }
  }
}

TEST(KheperaProblem, EpisodesPerBatch) {
  const Eigen::MatrixXd four = random_candidates(4, 5);
  const Eigen::MatrixXd five = random_candidates(5, 6);

  nk::Khepera alone(json{{"scenario", 1}});
  evaluate(alone, four, 1);
  EXPECT_EQ(alone.episodes(), 4u);
  EXPECT_EQ(alone.robots_per_episode(), 1u);

  nk::Khepera obstacle(json{{"scenario", 2}});
  evaluate(obstacle, four, 1);
  EXPECT_EQ(obstacle.episodes(), 4u);
  EXPECT_EQ(obstacle.robots_per_episode(), 2u);

  nk::Khepera pairs({{"scenario", 3}, {"robots", 2}});
  evaluate(pairs, four, 1);
  EXPECT_EQ(pairs.episodes(), 2u);  // a batch of 4 is two episodes of two robots
  evaluate(pairs, five, 1);
  EXPECT_EQ(pairs.episodes(), 5u);  // 5 = 2 + 2 + 1 with a filler

  nk::Khepera triples({{"scenario", 3}, {"robots", 3}});
  EXPECT_EQ(triples.robots_per_episode(), 3u);
  evaluate(triples, five, 1);
  EXPECT_EQ(triples.episodes(), 2u);
}

TEST(KheperaProblem, ScenarioThreeScoresEachRobot) {
  // Candidate 0 spins in place (left bias +, right bias -): about 0.
  // Candidate 1 is a smooth Braitenberg vehicle written as a network:
  // a = 2 (3 - 2 sum_j W_j s_j), wheel = 2 sigmoid(a) - 1 = tanh(a / 2).
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(22, 2);
  x(8, 0) = 20.0;
  x(19, 0) = -20.0;
  for (int j = 0; j < 8; ++j) {
    x(j, 1) = -4.0 * nk::BraitenbergController::kDefaultLeft[j];
    x(11 + j, 1) = -4.0 * nk::BraitenbergController::kDefaultRight[j];
  }
  x(8, 1) = 6.0;
  x(19, 1) = 6.0;
  nk::Khepera p({{"scenario", 3}, {"robots", 2}});
  const Eigen::VectorXd v = evaluate(p, x, 4);
  EXPECT_EQ(p.episodes(), 1u);
  EXPECT_LT(v[0], 0.05);  // dV = V, a little below 1 (ramp, slip): F = V (1 - sqrt V)
  EXPECT_GT(v[1], 0.3);
}

TEST(KheperaProblem, FixedObstacleControllerVector) {
  std::vector<double> w(22, 0.0);
  w[8] = 20.0;
  w[19] = -20.0;  // the obstacle spins in place
  nk::Khepera p({{"scenario", 2}, {"obstacle_controller", w}});
  const Eigen::VectorXd v = evaluate(p, random_candidates(3, 9), 2);
  for (Eigen::Index c = 0; c < v.size(); ++c) EXPECT_TRUE(v[c] >= 0.0 && v[c] <= 1.0);
}

TEST(KheperaProblem, EachFillerRobotHasItsOwnNetwork) {
  // Scenario 3 with four robots and one candidate: three fillers driven by
  // a recurrent network. Each must keep its own previous outputs: the
  // episode equals one simulated with three separate controllers.
  std::vector<double> w(22, 0.0);
  w[0] = 3.0;
  w[8] = 1.0;
  w[9] = 4.0;  // strong self weights: the state matters
  w[10] = -3.0;
  w[19] = -1.0;
  w[20] = 4.0;
  w[21] = 2.0;
  const Eigen::MatrixXd x = random_candidates(1, 5);
  nk::Khepera p({{"scenario", 3}, {"robots", 4}, {"obstacle_controller", w}});
  const Eigen::VectorXd v = evaluate(p, x, 8);

  nk::Simulator sim(p.settings().sim, 4);
  std::vector<nk::NeuralController> nets(4, nk::NeuralController(p.settings().initial_output));
  nets[0].set_weights(x.col(0).data());
  for (std::size_t i = 1; i < 4; ++i) nets[i].set_weights(w.data());
  std::vector<nk::Controller*> drivers{&nets[0], &nets[1], &nets[2], &nets[3]};
  std::vector<nk::FitnessTerms> terms(4);
  noisebench::Rng rng(8);
  sim.run_episode(drivers, p.settings().steps, rng, terms);
  EXPECT_EQ(v[0], terms[0].fitness);
}

TEST(KheperaProblem, RejectsInvalidParameters) {
  EXPECT_EQ(rejection({{"scenario", 3}, {"robots", 1}}), "khepera: robots must be >= 2 in scenario 3, got 1");
  EXPECT_EQ(rejection({{"scenario", 4}}), "khepera: scenario must be 1, 2, 3 or \"swarm\", got 4");
  EXPECT_NE(rejection({{"robot_radius", -0.01}}).find("khepera: robot_radius must be a number > 0, got -0.01"),
            std::string::npos);
  EXPECT_NE(rejection({{"sensor_range", -0.05}}).find("khepera: sensor_range must"), std::string::npos);
  EXPECT_NE(rejection({{"sensor_noise", -0.1}}).find("khepera: sensor_noise must"), std::string::npos);
  EXPECT_NE(rejection({{"steps", 0}}).find("khepera: steps must"), std::string::npos);
  EXPECT_NE(rejection({{"substeps", 0}}).find("khepera: substeps must"), std::string::npos);
  EXPECT_NE(rejection({{"slip", 1.0}}).find("khepera: slip must"), std::string::npos);
  EXPECT_NE(rejection({{"v_max", 0.0}}).find("khepera: v_max must"), std::string::npos);
  EXPECT_NE(rejection({{"sensor_model", "sonar"}}).find("khepera: sensor_model must be one of linear, enki"),
            std::string::npos);
  EXPECT_NE(rejection({{"fitness", "mean"}}).find("khepera: fitness must be one of episode, per_step"),
            std::string::npos);
  EXPECT_NE(rejection({{"stepz", 10}}).find("unknown parameter 'stepz'"), std::string::npos);
  EXPECT_EQ(rejection({{"arena_corner", 0.6}}), "khepera: arena_corner must be in [0, arena_size / 2), got 0.6");
  EXPECT_EQ(rejection({{"enki_c", 0.5}}), "khepera: enki_c must be > enki_x0^2, got 0.5");
  EXPECT_EQ(rejection({{"robot_radius", 0.5}}),
            "khepera: robot_radius must leave room for a robot (2 (robot_radius + wall_clearance) < arena_size), "
            "got 0.5");
  EXPECT_NE(rejection({{"scenario", 3}, {"robots", 1000}}).find("khepera: robots must fit in the arena"),
            std::string::npos);
  const std::string obstacle = "khepera: obstacle_controller must be \"braitenberg\" or a list of 22 finite numbers";
  EXPECT_EQ(rejection({{"obstacle_controller", {1, 2, 3}}}), obstacle + ", got [1,2,3]");
  EXPECT_EQ(rejection({{"obstacle_controller", "bratenberg"}}), obstacle + ", got \"bratenberg\"");
  EXPECT_EQ(rejection({{"obstacle_controller", 7}}), obstacle + ", got 7");
  EXPECT_NE(rejection({{"wheel_acceleration", 0}}).find("khepera: wheel_acceleration must be a number > 0, got 0"),
            std::string::npos);
  EXPECT_NE(
      rejection({{"motor_model", "instantaneous"}}).find("khepera: motor_model must be one of acceleration, instant"),
      std::string::npos);
  EXPECT_EQ(rejection({{"scenario", 3}, {"robots", 5}}), "(accepted)");
}

TEST(KheperaProblem, RejectsBadCandidates) {
  nk::Khepera p(json::object());
  noisebench::Rng rng(1);
  Eigen::VectorXd out(2);
  EXPECT_THROW(p.evaluate(Eigen::MatrixXd::Zero(21, 2), out, rng), noisebench::EvaluationError);
  EXPECT_THROW(p.evaluate(Eigen::MatrixXd::Zero(22, 3), out, rng), noisebench::EvaluationError);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(22, 2);
  bad(3, 1) = std::nan("");
  EXPECT_THROW(p.evaluate(bad, out, rng), noisebench::EvaluationError);
}

TEST(KheperaProblem, TrajectoryMatchesTheEvaluation) {
  const Eigen::MatrixXd x = random_candidates(1, 12);
  for (int scenario : {1, 2, 3}) {
    nk::Khepera p({{"scenario", scenario}, {"steps", 50}});
    const double value = evaluate(p, x, 31)[0];
    noisebench::Rng rng(31);
    const json t = p.trajectory(x.col(0), rng);
    EXPECT_EQ(t.at("format"), "noisebench-khepera-trajectory");
    EXPECT_EQ(t.at("scenario"), scenario);
    EXPECT_EQ(t.at("arena").at("walls").size(), 8u);
    const json& robots = t.at("robots");
    ASSERT_EQ(robots.size(), scenario == 1 ? 1u : 2u);
    const json& r0 = robots[0];
    EXPECT_EQ(r0.at("role"), "candidate");
    EXPECT_EQ(r0.at("fitness").at("fitness").get<double>(), value);  // the same episode
    EXPECT_EQ(r0.at("x").size(), 51u);
    EXPECT_EQ(r0.at("heading").size(), 51u);
    EXPECT_EQ(r0.at("sensors").size(), 50u);
    EXPECT_EQ(r0.at("sensors")[0].size(), 8u);
    EXPECT_EQ(r0.at("wheels")[0].size(), 2u);
    EXPECT_EQ(r0.at("wheel_speeds").size(), 50u);
    EXPECT_EQ(t.at("motor_model"), "acceleration");
    // The first step starts from rest: the wheels move at most half of
    // wheel_acceleration x control_period (times the slip) on average.
    for (const auto& v : r0.at("wheel_speeds")[0]) EXPECT_LE(std::abs(v.get<double>()), 0.5 * 0.08 * 0.128 * 1.1);
    EXPECT_EQ(r0.at("weights").size(), 22u);
    if (scenario > 1) {
      EXPECT_EQ(robots[1].at("role"), scenario == 2 ? "obstacle" : "filler");
    }
  }
}

TEST(KheperaProblem, RecordWritesJson) {
  nk::Khepera p({{"scenario", 2}, {"steps", 20}});
  const auto path = std::filesystem::temp_directory_path() / "khepera_record_test.json";
  noisebench::Rng rng(2);
  p.record(random_candidates(1, 3).col(0), rng, path.string());
  std::ifstream in(path);
  const json t = json::parse(in);
  EXPECT_EQ(t.at("robots").size(), 2u);
  EXPECT_EQ(t.at("robots")[1].at("y").size(), 21u);
  std::filesystem::remove(path);
  EXPECT_THROW(p.record(random_candidates(1, 3).col(0), rng, "/nonexistent-dir/x.json"), noisebench::EvaluationError);
}

TEST(KheperaPlugin, LoadsThroughTheRealLoader) {
  noisebench::Registry reg;
  reg.load_directory(NOISEBENCH_TEST_PLUGIN_DIR);
  auto p = reg.make_problem("khepera", {{"scenario", 3}});
  ASSERT_TRUE(p);
  const noisebench::ProblemInfo info = p->info();
  EXPECT_EQ(info.dimension, 22);
  EXPECT_EQ(info.sense, noisebench::Sense::maximize);
  EXPECT_TRUE(info.stochastic);
  EXPECT_FALSE(info.bounds.has_value());
  const Eigen::MatrixXd x = random_candidates(4, 8);
  Eigen::VectorXd via_plugin(4);
  noisebench::Rng rng(5);
  p->evaluate(x, via_plugin, rng);
  // The plugin computes what the class computes.
  nk::Khepera direct(json{{"scenario", 3}});
  EXPECT_EQ(evaluate(direct, x, 5), via_plugin);
  // Its factory refuses bad parameters with the plugin's message.
  try {
    reg.make_problem("khepera", {{"scenario", 3}, {"robots", 1}});
    FAIL() << "accepted robots = 1 in scenario 3";
  } catch (const noisebench::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("khepera: robots must be >= 2 in scenario 3, got 1"), std::string::npos);
  }
}
