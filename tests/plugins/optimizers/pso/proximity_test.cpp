// The `proximity` topology (topology.hpp, docs/swarm-learning.md): the
// neighbourhoods come from the graph the problem publishes with each batch.
// With a fixed complete graph it must run exactly as `global`, with the ring
// graph exactly as `ring` (bit-identical runs, standard and noise-resistant),
// and without any graph it falls back to the ring and says so.
#include "pso_harness.hpp"
#include "topology.hpp"

#include <noisebench/neighbourhood.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

namespace {

using nlohmann::json;
using noisebench::NeighbourhoodGraph;

/// 6-D sphere whose batches come with a fixed graph over their columns.
class GraphSphere final : public noisebench::Problem {
 public:
  enum class Graph { none, complete, ring };
  explicit GraphSphere(Graph graph) : graph_(graph) {}
  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = 6;
    i.bounds = noisebench::Box::uniform(6, -5.12, 5.12);
    i.init_box = i.bounds;
    i.optimum = 0.0;
    return i;
  }
  void evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out, noisebench::Rng&) override {
    evaluate_true(x, out);
    columns_ = static_cast<std::size_t>(x.cols());
    ++batches;
  }
  void evaluate_true(const noisebench::CandidatesRef& x, noisebench::ValuesRef out) override {
    out = x.colwise().squaredNorm().transpose();
  }
  bool neighbourhood(NeighbourhoodGraph& out) const override {
    switch (graph_) {
      case Graph::none:
        return false;
      case Graph::complete:
        out = NeighbourhoodGraph::complete(columns_);
        return true;
      case Graph::ring:
        out = NeighbourhoodGraph::ring(columns_, 1);
        return true;
    }
    return false;
  }
  int batches = 0;

 private:
  Graph graph_;
  std::size_t columns_ = 0;
};

pso_test::Outcome run(const std::string& optimizer, const std::string& topology, GraphSphere::Graph graph,
                      double sigma = 0.0) {
  pso_test::Setup s;
  s.optimizer = optimizer;
  s.optimizer_params = {{"swarm_size", 12}, {"topology", topology}};
  s.custom_problem = std::make_unique<GraphSphere>(graph);
  s.gaussian_sigma = sigma;
  s.budget = 2400;
  s.seed = 25;
  return run(std::move(s));
}

void expect_identical(const pso_test::Outcome& a, const pso_test::Outcome& b) {
  ASSERT_EQ(a.reports.size(), b.reports.size());
  for (std::size_t t = 0; t < a.reports.size(); ++t) {
    ASSERT_EQ(a.reports[t].recommendation, b.reports[t].recommendation) << "iteration " << t;
    ASSERT_EQ(a.reports[t].believed, b.reports[t].believed) << "iteration " << t;
    ASSERT_EQ(a.reports[t].population_mean, b.reports[t].population_mean) << "iteration " << t;
  }
  EXPECT_EQ(a.result.recommendation, b.result.recommendation);
  EXPECT_EQ(a.result.population, b.result.population);
  EXPECT_EQ(a.result.population_believed, b.result.population_believed);
  EXPECT_EQ(a.used, b.used);
}

class Proximity : public testing::TestWithParam<std::string> {};

TEST_P(Proximity, WithACompleteGraphRunsExactlyAsGlobal) {
  const auto global = run(GetParam(), "global", GraphSphere::Graph::none, 1.0);
  const auto proximity = run(GetParam(), "proximity", GraphSphere::Graph::complete, 1.0);
  expect_identical(global, proximity);
  // The swarm really moved: otherwise "identical" would say little.
  EXPECT_LT(proximity.true_value, proximity.reports.front().believed);
  EXPECT_NE(proximity.result.message.find("11.0000 distinct neighbours per particle per move"), std::string::npos)
      << proximity.result.message;
}

TEST_P(Proximity, WithTheRingGraphRunsExactlyAsTheRing) {
  const auto ring = run(GetParam(), "ring", GraphSphere::Graph::none, 1.0);
  const auto proximity = run(GetParam(), "proximity", GraphSphere::Graph::ring, 1.0);
  expect_identical(ring, proximity);
  EXPECT_NE(proximity.result.message.find("2.0000 distinct neighbours per particle per move"), std::string::npos)
      << proximity.result.message;
  // The ring and global differ on this problem, so the two equalities above
  // are not the same fact twice.
  const auto global = run(GetParam(), "global", GraphSphere::Graph::none, 1.0);
  EXPECT_NE(global.result.recommendation, ring.result.recommendation);
}

TEST_P(Proximity, WithoutAGraphFallsBackToTheRingAndSaysSo) {
  const auto ring = run(GetParam(), "ring", GraphSphere::Graph::none, 1.0);
  const auto proximity = run(GetParam(), "proximity", GraphSphere::Graph::none, 1.0);
  expect_identical(ring, proximity);
  EXPECT_NE(proximity.result.message.find("topology proximity: the problem published no neighbourhood graph, so "
                                          "every move used the fallback ring with one neighbour on each side"),
            std::string::npos)
      << proximity.result.message;
  EXPECT_EQ(ring.result.message.find("proximity"), std::string::npos) << ring.result.message;
}

INSTANTIATE_TEST_SUITE_P(StandardAndNoiseResistant, Proximity, testing::Values("pso", "pso_min", "pso_avg"));

TEST(Proximity, ThroughTheLoadedPluginTheSphereFallsBack) {
  // A bundled problem that publishes nothing, through the real loader.
  pso_test::Setup s;
  s.optimizer = "pso_avg";
  s.optimizer_params = {{"swarm_size", 10}, {"topology", "proximity"}};
  s.problem = "sphere";
  s.problem_params = {{"dimension", 5}};
  s.budget = 400;
  const auto out = pso_test::run(std::move(s));
  EXPECT_NE(out.result.message.find("fallback ring"), std::string::npos) << out.result.message;
}

TEST(Proximity, OcbaRefusesProximity) {
  try {
    pso_test::registry().make_optimizer("pso_ocba", json{{"topology", "proximity"}});
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pso_ocba: topology must be ring, global or von_neumann (proximity is for "
                                         "pso, pso_min, pso_avg and pso_er), got \"proximity\""),
              std::string::npos)
        << e.what();
  }
}

/// An objective that publishes a given graph with every evaluation.
class Publishing final : public noisebench::Objective {
 public:
  explicit Publishing(NeighbourhoodGraph g) : g_(std::move(g)) {}
  const noisebench::ProblemInfo& info() const noexcept override { return info_; }
  std::int64_t budget() const noexcept override { return 0; }
  std::int64_t used() const noexcept override { return 0; }
  bool stopped() const noexcept override { return true; }
  noisebench::EvalResult evaluate(const noisebench::CandidatesRef&, noisebench::ValuesRef) noexcept override {
    return {};
  }
  const NeighbourhoodGraph* neighbourhood() const noexcept override { return &g_; }

 private:
  noisebench::ProblemInfo info_;
  NeighbourhoodGraph g_;
};

TEST(ProximityNeighbourhood, MapsSampleColumnsToParticlesAndUnitesWithinAnIteration) {
  using noisebench::pso::Neighbourhood;
  using noisebench::pso::Topology;
  Neighbourhood hood(Topology::proximity, 3, 1);
  // Six columns, two samples per particle: columns 1 and 2 are particles 0
  // and 1; column 5 (particle 2) with column 4 (itself) adds nothing.
  NeighbourhoodGraph first(6);
  first.connect(1, 2);
  first.connect(4, 5);
  hood.observe(Publishing(first), 2, Neighbourhood::Update::replace);
  EXPECT_TRUE(hood.graph().connected(0, 1));
  EXPECT_EQ(hood.graph().edge_count(), 1u);
  NeighbourhoodGraph second(6);
  second.connect(0, 4);  // particles 0 and 2
  hood.observe(Publishing(second), 2, Neighbourhood::Update::unite);
  EXPECT_EQ(hood.graph().edge_count(), 2u);
  EXPECT_TRUE(hood.graph().connected(0, 2));
  hood.observe(Publishing(second), 2, Neighbourhood::Update::replace);
  EXPECT_EQ(hood.graph().edge_count(), 1u);
  // Particle 1 is isolated now: it follows itself; 0 and 2 follow the better.
  const std::vector<double> values{3.0, 1.0, 2.0};
  std::vector<int> best(3);
  hood.best(values, noisebench::Sense::minimize, best);
  EXPECT_EQ(best, (std::vector<int>{2, 1, 2}));
  EXPECT_EQ(hood.moves(), 1);
  EXPECT_EQ(hood.degree_sum(), 2);
}

TEST(ProximityNeighbourhood, WithoutSelfAParticleWithGraphNeighboursLeavesItselfOut) {
  using noisebench::pso::Neighbourhood;
  using noisebench::pso::Topology;
  NeighbourhoodGraph g(3);
  g.connect(0, 1);
  const std::vector<double> values{1.0, 3.0, 2.0};
  std::vector<int> best(3);
  Neighbourhood with_self(Topology::proximity, 3, 1, true);
  with_self.observe(Publishing(g), 1, Neighbourhood::Update::replace);
  with_self.best(values, noisebench::Sense::minimize, best);
  EXPECT_EQ(best, (std::vector<int>{0, 0, 2}));
  // Particle 0 follows its only neighbour although it is itself better;
  // particle 2, alone in the graph, still follows itself.
  Neighbourhood without_self(Topology::proximity, 3, 1, false);
  without_self.observe(Publishing(g), 1, Neighbourhood::Update::replace);
  without_self.best(values, noisebench::Sense::minimize, best);
  EXPECT_EQ(best, (std::vector<int>{1, 0, 2}));
}

TEST(Proximity, AsynchronousUpdatesAreRefused) {
  try {
    pso_test::registry().make_optimizer("pso", json{{"topology", "proximity"}, {"update", "asynchronous"}});
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("update must be \"synchronous\" with topology \"proximity\""),
              std::string::npos)
        << e.what();
  }
}

TEST(NeighbourhoodGraph, KeepsSortedUndirectedEdgesWithoutSelfLoops) {
  NeighbourhoodGraph g(5);
  g.connect(3, 1);
  g.connect(1, 3);
  g.connect(1, 0);
  g.connect(2, 2);
  EXPECT_EQ(g.edge_count(), 2u);
  EXPECT_EQ(std::vector<int>(g.neighbours(1).begin(), g.neighbours(1).end()), (std::vector<int>{0, 3}));
  EXPECT_TRUE(g.connected(3, 1));
  EXPECT_FALSE(g.connected(2, 2));
  EXPECT_FALSE(g.connected(0, 9));
  EXPECT_THROW(g.connect(0, 5), std::out_of_range);
  EXPECT_EQ(NeighbourhoodGraph::complete(4).edge_count(), 6u);
  EXPECT_EQ(NeighbourhoodGraph::ring(5, 1).edge_count(), 5u);
  EXPECT_EQ(NeighbourhoodGraph::ring(2, 1).edge_count(), 1u);
  g.reset(3);
  EXPECT_EQ(g.size(), 3u);
  EXPECT_EQ(g.edge_count(), 0u);
}

}  // namespace
