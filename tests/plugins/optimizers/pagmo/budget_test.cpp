// The budget is noisebench's: never exceeded, also when it ends inside a
// generation or inside the initial population, and for the algorithms that
// evaluate a variable number of points (compass_search, simulated_annealing);
// batches where pagmo2 evaluates a population; per-generation reports.
#include "pagmo_harness.hpp"

namespace pgtest {
namespace {

using nlohmann::json;

const std::vector<std::string> kAll = {
    "bee_colony", "cmaes", "compass_search",      "de",  "de1220", "gaco", "gwo", "ihs", "pso", "pso_gen", "sade",
    "sea",        "sga",   "simulated_annealing", "xnes"};

json params(const std::string& a) {
  json p = {{"algorithm", a}};
  if (a == "gaco") p["options"] = {{"ker", 10}};
  return p;
}

TEST(PagmoBudget, SpentExactlyAndNeverExceeded) {
  // 13: inside the initial population of 20; 27: inside the first
  // generation; 537: inside a later one.
  for (const auto& a : kAll) {
    for (std::int64_t budget : {13, 27, 537}) {
      SCOPED_TRACE(a + " budget " + std::to_string(budget));
      const Outcome o = run(params(a), budget, 0, 4, 0.1);
      EXPECT_EQ(o.used, budget);
      EXPECT_EQ(o.seen, budget);  // nothing evaluated beyond the Objective's count
      EXPECT_FALSE(o.failed);
      EXPECT_EQ(o.result.recommendation.size(), 4);
      EXPECT_TRUE(std::isfinite(o.result.believed));
      EXPECT_LE(o.max_abs, 5.12);  // inside the bounds (cmaes and xnes force them)
    }
  }
}

TEST(PagmoBudget, VariableEvaluationAlgorithmsRestartUntilTheBudgetIsSpent) {
  // compass_search stops on its own once the step is small; simulated
  // annealing runs a fixed schedule of 10 * 20 * 4 = 800 evaluations per call.
  for (const char* a : {"compass_search", "simulated_annealing"}) {
    for (std::int64_t budget : {1001, 5003}) {
      const Outcome o = run({{"algorithm", a}}, budget, 1, 4);
      EXPECT_EQ(o.used, budget) << a;
      EXPECT_EQ(o.seen, budget) << a;
      EXPECT_LT(o.result.believed, 1.0) << a;
    }
  }
  const Outcome o = run({{"algorithm", "simulated_annealing"}}, 20 + 800 * 2 + 5, 1, 4);
  EXPECT_NE(o.result.message.find("(2 completed evolve calls)"), std::string::npos) << o.result.message;
}

TEST(PagmoBudget, RecommendationIsTheBestObservedPoint) {
  // With noise, the recommendation's believed value is the smallest observed
  // value; without noise it is the true value of the point.
  const Outcome clean = run({{"algorithm", "de"}}, 400, 0, 4);
  EXPECT_EQ(clean.result.believed, sphere_value(clean.result.recommendation));
  const Outcome noisy = run({{"algorithm", "de"}}, 400, 0, 4, 1.0);
  EXPECT_LT(noisy.result.believed, sphere_value(noisy.result.recommendation));
}

TEST(PagmoBudget, PopulationsAreEvaluatedAsBatches) {
  const Outcome de = run({{"algorithm", "de"}}, 100, 0, 4);
  ASSERT_FALSE(de.batches.empty());
  EXPECT_EQ(de.batches.front(), 20);       // the initial population
  EXPECT_EQ(de.batches.size(), 1u + 80u);  // de itself evaluates one trial at a time
  const Outcome gen = run({{"algorithm", "pso_gen"}}, 20 * 5 + 7, 0, 4);
  EXPECT_EQ(gen.batches, (std::vector<Eigen::Index>{20, 20, 20, 20, 20, 7}));
}

TEST(PagmoBudget, EveryGenerationIsReported) {
  const Outcome o = run({{"algorithm", "de"}}, 20 + 20 * 10 + 5, 0, 4);
  ASSERT_EQ(o.reports.size(), 12u);  // the initial population, 10 generations, the cut one
  for (std::size_t i = 0; i < o.reports.size(); ++i) {
    EXPECT_EQ(o.reports[i].iteration, static_cast<std::int64_t>(i));
    EXPECT_EQ(o.reports[i].evaluations, std::min<std::int64_t>(20 + 20 * static_cast<std::int64_t>(i), 225));
    EXPECT_TRUE(std::isfinite(o.reports[i].population_mean));
    if (i > 0) {
      EXPECT_LE(o.reports[i].believed, o.reports[i - 1].believed);
    }
  }
  EXPECT_EQ(o.result.iterations, 11);
  const Outcome sparse = run({{"algorithm", "de"}, {"report_every", 5}}, 20 + 20 * 10, 0, 4);
  ASSERT_EQ(sparse.reports.size(), 3u);
  EXPECT_EQ(sparse.reports[1].iteration, 5);
  EXPECT_EQ(sparse.reports[2].evaluations, 220);
}

TEST(PagmoBudget, BudgetSmallerThanThePopulation) {
  const Outcome o = run({{"algorithm", "cmaes"}}, 3, 0, 4);
  EXPECT_EQ(o.used, 3);
  EXPECT_EQ(o.result.population.cols(), 1);  // no pagmo2 population was completed
  EXPECT_TRUE(std::isfinite(o.result.believed));
}

}  // namespace
}  // namespace pgtest
