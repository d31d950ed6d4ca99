// Evaluation accounting of the PSO family: N per standard iteration, 2N per
// re-evaluating one (two batches of N), a partial last iteration, and never a
// single evaluation past the budget.
#include "pso_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using nlohmann::json;

pso_test::Outcome run_budget(const std::string& optimizer, std::int64_t budget, int swarm = 20) {
  pso_test::Setup s;
  s.optimizer = optimizer;
  s.optimizer_params = {{"swarm_size", swarm}};
  s.problem_params = {{"dimension", 4}};
  s.budget = budget;
  return pso_test::run(std::move(s));
}

TEST(PsoBudget, StandardIterationsEvaluateTheSwarmAsOneBatch) {
  const auto out = run_budget("pso", 8000);
  ASSERT_EQ(out.calls.size(), 400u);  // the paper's 400 iterations of 20 particles
  for (const auto& c : out.calls) {
    EXPECT_EQ(c.asked, 20);
    EXPECT_EQ(c.evaluated, 20);
  }
  // Reported as iteration 0 (the initial swarm), then 1, ..., 399.
  ASSERT_EQ(out.reports.size(), 400u);
  EXPECT_EQ(out.result.iterations, 399);
  for (std::size_t t = 0; t < out.reports.size(); ++t) {
    EXPECT_EQ(out.reports[t].iteration, static_cast<std::int64_t>(t));
    EXPECT_EQ(out.reports[t].evaluations, 20 * static_cast<std::int64_t>(t + 1));
  }
}

TEST(PsoBudget, ReevaluatingIterationsCostExactlyTwoN) {
  for (const std::string opt : {"pso_min", "pso_avg"}) {
    const auto out = run_budget(opt, 8000);
    // Iteration 0 (the initial swarm): N. Then positions (N) and personal bests (N) per iteration.
    ASSERT_GE(out.calls.size(), 3u);
    EXPECT_EQ(out.calls[0].asked, 20);
    EXPECT_EQ(out.calls[0].evaluated, 20);
    for (std::size_t c = 1; c < out.calls.size(); ++c) {
      EXPECT_EQ(out.calls[c].asked, 20) << opt << " call " << c;
    }
    ASSERT_GE(out.reports.size(), 3u);
    EXPECT_EQ(out.reports[0].iteration, 0);
    EXPECT_EQ(out.reports[0].evaluations, 20);
    for (std::size_t t = 1; t + 1 < out.reports.size(); ++t) {
      EXPECT_EQ(out.reports[t].iteration, static_cast<std::int64_t>(t)) << opt;
      EXPECT_EQ(out.reports[t].evaluations - out.reports[t - 1].evaluations, 40) << opt << " iteration " << t;
    }
    // 20 + 199 * 40 = 7980; iteration 200 moves the swarm once more without re-evaluation.
    EXPECT_EQ(out.result.iterations, 200) << opt;
    EXPECT_EQ(out.reports.back().iteration, 200) << opt;
    EXPECT_EQ(out.reports.back().evaluations, 8000) << opt;
    EXPECT_EQ(out.used, 8000) << opt;
  }
}

// Iterations after the initial swarm (iteration 0), the last one possibly partial.
std::int64_t expected_iterations(bool reevaluate, std::int64_t budget, std::int64_t n) {
  if (budget <= n) return 0;
  const std::int64_t per = reevaluate ? 2 * n : n;
  return (budget - n + per - 1) / per;
}

TEST(PsoBudget, NeverExceededAndFullySpentForAnyBudget) {
  for (const std::string opt : {"pso", "pso_min", "pso_avg"}) {
    const bool re = opt != "pso";
    for (std::int64_t budget : {0, 1, 7, 19, 20, 21, 39, 40, 41, 59, 60, 61, 99, 101, 1001, 7999, 8001}) {
      const auto out = run_budget(opt, budget);
      EXPECT_EQ(out.used, budget) << opt << " budget " << budget;
      std::int64_t total = 0;
      for (const auto& c : out.calls) {
        EXPECT_LE(c.evaluated, c.asked);
        total += c.evaluated;
      }
      EXPECT_EQ(total, budget) << opt << " budget " << budget;
      EXPECT_EQ(out.result.iterations, expected_iterations(re, budget, 20)) << opt << " budget " << budget;
      for (const auto& r : out.reports) EXPECT_LE(r.evaluations, budget);
      if (budget == 0) {
        EXPECT_EQ(out.result.population.cols(), 0);
        continue;
      }
      // Only evaluated particles hold personal bests; each believed value is finite.
      EXPECT_EQ(out.result.population.cols(), std::min<std::int64_t>(budget, 20)) << opt << " budget " << budget;
      EXPECT_TRUE(out.result.population_believed.allFinite());
      EXPECT_TRUE(std::isfinite(out.result.believed));
      EXPECT_EQ(out.result.believed, out.result.population_believed.minCoeff());
    }
  }
}

TEST(PsoBudget, OddSwarmSizesAndBudgets) {
  for (int swarm : {1, 3, 7}) {
    for (std::int64_t budget : {5, 13, 50, 101}) {
      for (const std::string opt : {"pso", "pso_avg"}) {
        const auto out = run_budget(opt, budget, swarm);
        EXPECT_EQ(out.used, budget);
        EXPECT_EQ(out.result.iterations, expected_iterations(opt != "pso", budget, swarm))
            << opt << " swarm " << swarm << " budget " << budget;
      }
    }
  }
}

TEST(PsoBudget, ReportsCarryTheRecommendationAndMeans) {
  const auto out = run_budget("pso_avg", 2000);
  for (const auto& r : out.reports) {
    ASSERT_EQ(r.recommendation.size(), 4);
    EXPECT_LE(r.believed, r.population_mean);
    EXPECT_TRUE(std::isfinite(r.positions_mean));
  }
  // The last report describes the returned result.
  EXPECT_EQ(out.reports.back().recommendation, out.result.recommendation);
  EXPECT_EQ(out.reports.back().believed, out.result.believed);
  EXPECT_DOUBLE_EQ(out.reports.back().population_mean, out.result.population_believed.mean());
}

TEST(PsoBudget, StandardRecommendationNeverWorsensWithoutNoise) {
  const auto out = run_budget("pso", 4000);
  for (std::size_t t = 1; t < out.reports.size(); ++t) {
    EXPECT_LE(out.reports[t].believed, out.reports[t - 1].believed);
    EXPECT_LE(out.reports[t].population_mean, out.reports[t - 1].population_mean);
  }
}

}  // namespace
