// The Khepera "swarm" scenario (problem.hpp, docs/swarm-learning.md): the
// episodes of scenario 3 plus the contact graph published with each batch.
#include <noisebench/khepera/problem.hpp>

#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>
#include <noisebench/neighbourhood.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace nk = noisebench::khepera;
using nlohmann::json;
using noisebench::NeighbourhoodGraph;

namespace {

Eigen::MatrixXd random_candidates(Eigen::Index n, std::uint64_t seed) {
  noisebench::Rng rng(seed);
  Eigen::MatrixXd x(22, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < 22; ++i) x(i, j) = rng.uniform(-20.0, 20.0);
  }
  return x;
}

struct Evaluated {
  Eigen::VectorXd values;
  NeighbourhoodGraph graph;
  bool published = false;
};

Evaluated evaluate(nk::Khepera& p, const Eigen::MatrixXd& x, std::uint64_t seed) {
  noisebench::Rng rng(seed);
  Evaluated e;
  e.values.resize(x.cols());
  p.evaluate(x, e.values, rng);
  e.published = p.neighbourhood(e.graph);
  return e;
}

std::string rejection(const json& params) {
  try {
    nk::Khepera p(params);
  } catch (const noisebench::ParameterError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::vector<int> list(const NeighbourhoodGraph& g, std::size_t i) {
  return {g.neighbours(i).begin(), g.neighbours(i).end()};
}

}  // namespace

TEST(KheperaSwarm, RobotsPlacedByHandGiveExactlyTheEdgesWithinRange) {
  nk::Khepera p({{"scenario", "swarm"}, {"robots", 5}, {"comm_range", 0.2}});
  nk::Simulator& sim = p.simulator();
  // 0-1: 0.15 m apart (in range); 0-2: 0.25 m (out); 2-3: 0.19 m (in);
  // 1-2: 0.29 m, 1-3 and 0-3 further; 4 alone in a far corner.
  sim.set_pose(0, {{0.30, 0.30}, 0.0});
  sim.set_pose(1, {{0.45, 0.30}, 1.0});
  sim.set_pose(2, {{0.30, 0.55}, 2.0});
  sim.set_pose(3, {{0.30, 0.74}, 3.0});
  sim.set_pose(4, {{0.80, 0.80}, 0.0});
  const NeighbourhoodGraph g = p.contacts_now();
  EXPECT_EQ(g.size(), 5u);
  EXPECT_EQ(g.edge_count(), 2u);
  EXPECT_EQ(list(g, 0), (std::vector<int>{1}));
  EXPECT_EQ(list(g, 1), (std::vector<int>{0}));
  EXPECT_EQ(list(g, 2), (std::vector<int>{3}));
  EXPECT_EQ(list(g, 3), (std::vector<int>{2}));
  EXPECT_TRUE(list(g, 4).empty());

  // A range of 0.25 m takes in 0-2 as well (0.25 apart), not yet 1-2 (0.29).
  nk::Khepera wider({{"scenario", "swarm"}, {"robots", 5}, {"comm_range", 0.2501}});
  for (std::size_t i = 0; i < 5; ++i) wider.simulator().set_pose(i, sim.pose(i));
  const NeighbourhoodGraph h = wider.contacts_now();
  EXPECT_EQ(h.edge_count(), 3u);
  EXPECT_TRUE(h.connected(0, 2));
  EXPECT_FALSE(h.connected(1, 2));
}

TEST(KheperaSwarm, CommLossZeroKeepsEveryContactAndOneDropsThemAll) {
  // A range wider than the arena: every pair of the episode is in contact.
  const Eigen::MatrixXd x = random_candidates(6, 3);
  nk::Khepera all({{"scenario", "swarm"}, {"robots", 6}, {"comm_range", 2.0}, {"comm_loss", 0.0}});
  const Evaluated a = evaluate(all, x, 11);
  ASSERT_TRUE(a.published);
  EXPECT_EQ(a.graph, NeighbourhoodGraph::complete(6));
  EXPECT_EQ(all.last_contacts(), NeighbourhoodGraph::complete(6));

  nk::Khepera none({{"scenario", "swarm"}, {"robots", 6}, {"comm_range", 2.0}, {"comm_loss", 1.0}});
  const Evaluated b = evaluate(none, x, 11);
  ASSERT_TRUE(b.published);
  EXPECT_EQ(b.graph.size(), 6u);
  EXPECT_EQ(b.graph.edge_count(), 0u);
  EXPECT_EQ(none.last_contacts(), NeighbourhoodGraph::complete(6));  // the contacts happened; all were lost
  // Loss 0 and 1 draw nothing: the episodes are those of scenario 3.
  EXPECT_EQ(a.values, b.values);
  nk::Khepera three({{"scenario", 3}, {"robots", 6}});
  EXPECT_EQ(evaluate(three, x, 11).values, a.values);
  EXPECT_FALSE(evaluate(three, x, 11).published);
}

TEST(KheperaSwarm, TheGraphIsReproducibleFromTheSeed) {
  const json params{{"scenario", "swarm"}, {"robots", 8}, {"comm_range", 0.3}, {"comm_loss", 0.3}};
  const Eigen::MatrixXd x = random_candidates(16, 5);
  nk::Khepera p(params), q(params);
  const Evaluated a = evaluate(p, x, 42);
  const Evaluated b = evaluate(q, x, 42);
  EXPECT_EQ(a.graph, b.graph);
  EXPECT_EQ(a.values, b.values);
  // Another seed, another arena: over a few seeds the graphs must differ.
  bool differs = false;
  for (std::uint64_t seed = 43; seed < 48 && !differs; ++seed) differs = !(evaluate(q, x, seed).graph == a.graph);
  EXPECT_TRUE(differs);
  EXPECT_GT(a.graph.edge_count(), 0u);
}

TEST(KheperaSwarm, ContactsDuringTheEpisodeIncludeThoseAtItsEnd) {
  const Eigen::MatrixXd x = random_candidates(8, 9);
  nk::Khepera during({{"scenario", "swarm"}, {"robots", 8}, {"comm_range", 0.25}, {"comm_at", "episode"}});
  nk::Khepera end({{"scenario", "swarm"}, {"robots", 8}, {"comm_range", 0.25}, {"comm_at", "end"}});
  const Evaluated d = evaluate(during, x, 7);
  const Evaluated e = evaluate(end, x, 7);
  EXPECT_EQ(d.values, e.values);  // same episode, only the contact rule differs
  EXPECT_GE(d.graph.edge_count(), e.graph.edge_count());
  for (std::size_t i = 0; i < 8; ++i) {
    for (int j : e.graph.neighbours(i)) EXPECT_TRUE(d.graph.connected(i, static_cast<std::size_t>(j)));
  }
  EXPECT_GT(d.graph.edge_count(), e.graph.edge_count());
  // The end rule is the contacts of the final poses.
  EXPECT_EQ(end.contacts_now(), e.graph);
}

TEST(KheperaSwarm, ABatchOfTwoNIsTwoEpisodesOfNRobotsEachScored) {
  constexpr int kRobots = 4;
  nk::Khepera p({{"scenario", "swarm"}, {"robots", kRobots}, {"comm_range", 2.0}});
  EXPECT_EQ(p.robots_per_episode(), 4u);
  const Eigen::MatrixXd x = random_candidates(2 * kRobots, 4);
  const Evaluated e = evaluate(p, x, 3);
  EXPECT_EQ(p.episodes(), 2u);
  for (Eigen::Index c = 0; c < x.cols(); ++c) EXPECT_TRUE(e.values[c] >= 0.0 && e.values[c] <= 1.0) << c;
  EXPECT_GT(e.values.maxCoeff(), 0.0);
  ASSERT_EQ(e.graph.size(), 8u);
  // Within an episode every pair met (range 2 m); across the two episodes
  // only the columns one robot drove twice (c and c + R) are linked.
  for (std::size_t a = 0; a < 8; ++a) {
    for (std::size_t b = a + 1; b < 8; ++b) {
      const bool same_episode = a / kRobots == b / kRobots;
      const bool same_robot = a % kRobots == b % kRobots;
      EXPECT_EQ(e.graph.connected(a, b), same_episode || same_robot) << a << "-" << b;
    }
  }
}

TEST(KheperaSwarm, TheBudgetCountsOneEvaluationPerScoredRobot) {
  nk::Khepera p({{"scenario", "swarm"}, {"robots", 4}, {"comm_range", 2.0}});
  const noisebench::ProblemInfo info = p.info();
  noisebench::NoiseStack noise;
  noisebench::Rng problem_rng(1), noise_rng(2);
  noisebench::BudgetedObjective objective(p, info, noise, 8, problem_rng, noise_rng);
  // Six candidates: an episode of four and one of two (plus two unscored fillers).
  Eigen::VectorXd f(6);
  auto r = objective.evaluate(random_candidates(6, 1), f);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(objective.used(), 6);
  EXPECT_EQ(p.episodes(), 2u);
  ASSERT_NE(objective.neighbourhood(), nullptr);
  EXPECT_EQ(objective.neighbourhood()->size(), 6u);
  // Columns 4 and 5 met each other; the fillers they met carry no candidate.
  EXPECT_EQ(list(*objective.neighbourhood(), 4), (std::vector<int>{0, 5}));
  // Four more asked, two left: one episode, two scored, the budget is spent.
  Eigen::VectorXd g(4);
  r = objective.evaluate(random_candidates(4, 2), g);
  EXPECT_EQ(r.status, noisebench::EvalStatus::budget_exhausted);
  EXPECT_EQ(r.evaluated, 2);
  EXPECT_EQ(objective.used(), 8);
  EXPECT_EQ(p.episodes(), 3u);
  ASSERT_NE(objective.neighbourhood(), nullptr);
  EXPECT_EQ(objective.neighbourhood()->size(), 2u);
  EXPECT_TRUE(std::isnan(g[2]) && std::isnan(g[3]));
  // Nothing left: no evaluation, no graph.
  r = objective.evaluate(random_candidates(1, 3), f.head(1));
  EXPECT_EQ(r.evaluated, 0);
  EXPECT_EQ(objective.neighbourhood(), nullptr);
}

TEST(KheperaSwarm, OtherScenariosPublishNoGraph) {
  for (const json& scenario : {json(1), json(2), json(3)}) {
    nk::Khepera p(json{{"scenario", scenario}});
    EXPECT_FALSE(evaluate(p, random_candidates(2, 1), 1).published) << scenario;
  }
}

TEST(KheperaSwarm, RejectsInvalidParameters) {
  EXPECT_EQ(rejection({{"scenario", "swarn"}}),
            "khepera: scenario must be 1, 2, 3 or \"swarm\", got \"swarn\"; did you mean 'swarm'?");
  EXPECT_EQ(rejection({{"scenario", 2.5}}), "khepera: scenario must be 1, 2, 3 or \"swarm\", got 2.5");
  EXPECT_EQ(rejection({{"scenario", "swarm"}, {"robots", 1}}), "khepera: robots must be >= 2 in scenario swarm, got 1");
  EXPECT_NE(rejection({{"scenario", "swarm"}, {"comm_loss", 1.5}}).find("khepera: comm_loss must"), std::string::npos);
  EXPECT_NE(rejection({{"scenario", "swarm"}, {"comm_range", 0}}).find("khepera: comm_range must be a number > 0"),
            std::string::npos);
  EXPECT_NE(
      rejection({{"scenario", "swarm"}, {"comm_at", "start"}}).find("khepera: comm_at must be one of episode, end"),
      std::string::npos);
  EXPECT_NE(rejection({{"scenario", "swarm"}, {"robots", 1000}}).find("khepera: robots must fit in the arena"),
            std::string::npos);
  EXPECT_EQ(rejection({{"scenario", "swarm"}, {"robots", 16}, {"arena_size", 2.0}}), "(accepted)");
}

TEST(KheperaSwarm, TrajectoryNamesTheScenario) {
  nk::Khepera p({{"scenario", "swarm"}, {"robots", 3}, {"steps", 5}});
  noisebench::Rng rng(1);
  EXPECT_EQ(p.trajectory(random_candidates(1, 1).col(0), rng).at("scenario"), "swarm");
}
