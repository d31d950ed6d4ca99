// Runs of ga / ga_min through the real loader: re-evaluation correcting a
// lucky evaluation, survival, the budget, bounds and a quality check.
#include "ga_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace {

using ga_test::registry;
using nlohmann::json;

constexpr double kLuck = 1e6;

struct LuckyRun {
  ga_test::Outcome outcome;
  std::unique_ptr<noisebench::Problem> sphere;
};

LuckyRun lucky_run(const std::string& component, std::int64_t lucky) {
  LuckyRun r;
  auto opt = registry().make_optimizer(component, {{"population_size", 10}});
  r.sphere = registry().make_problem("sphere", {{"dimension", 5}});
  noisebench::NoiseStack noise;
  noise.push(std::make_unique<ga_test::LuckyNoise>(lucky, kLuck), "lucky", r.sphere->info());
  r.outcome = ga_test::run(*opt, *r.sphere, noise, 1000, 9);
  return r;
}

double truth(noisebench::Problem& p, const Eigen::VectorXd& x) {
  Eigen::VectorXd f(1);
  p.evaluate_true(x, f);
  return f[0];
}

// Evaluation 0 is a member of the initial population; evaluation 13 is the
// fourth child of generation 1 (P = 10).
class GaLucky : public ::testing::TestWithParam<std::int64_t> {};

TEST_P(GaLucky, PlainGaKeepsBelievingTheLuckyParent) {
  auto r = lucky_run("ga", GetParam());
  const auto& res = r.outcome.result;
  // Nothing on the sphere can beat a value of -1e6: the lucky point stays the
  // recommendation with its lucky value for the whole run.
  EXPECT_LT(res.believed, -0.5 * kLuck);
  EXPECT_NEAR(res.believed, truth(*r.sphere, res.recommendation) - kLuck, 1e-6);
  EXPECT_LT(r.outcome.reports.back().believed, -0.5 * kLuck);
}

TEST_P(GaLucky, GaMinCorrectsTheLuckyParentAtItsNextReevaluation) {
  auto r = lucky_run("ga_min", GetParam());
  const auto& res = r.outcome.result;
  // The generation in which the lucky evaluation happened still believes it
  // (children are not re-evaluated in their own generation) ...
  const std::size_t lucky_generation = GetParam() < 10 ? 0 : 1;
  ASSERT_GT(r.outcome.reports.size(), lucky_generation + 1);
  EXPECT_LT(r.outcome.reports[lucky_generation].believed, -0.5 * kLuck);
  // ... the next re-evaluation corrects it (worst of -1e6 + f and f is f) ...
  for (std::size_t g = lucky_generation + 1; g < r.outcome.reports.size(); ++g) {
    EXPECT_GE(r.outcome.reports[g].believed, 0.0) << "generation " << g;
    EXPECT_GE(r.outcome.reports[g].population_mean, 0.0) << "generation " << g;
  }
  // ... and every final believed value is the point's exact value.
  EXPECT_EQ(res.believed, truth(*r.sphere, res.recommendation));
  for (Eigen::Index j = 0; j < res.population.cols(); ++j) {
    EXPECT_EQ(res.population_believed[j], truth(*r.sphere, res.population.col(j))) << "parent " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(InitialAndChild, GaLucky, ::testing::Values(0, 13));

TEST(GaSurvival, ParentsAreExactlyTheBestPOfParentsAndChildren) {
  // Plain GA under real Gaussian noise: replay survival from the recorded
  // batches (initial population, then one batch of children per generation)
  // and compare with what the optimizer reported and returned.
  for (const Eigen::Index p : {Eigen::Index{20}, Eigen::Index{7}}) {
    auto opt = registry().make_optimizer("ga", {{"population_size", p}});
    auto sphere = registry().make_problem("sphere", {{"dimension", 6}});
    noisebench::NoiseStack noise;
    noise.push(registry().make_noise("gaussian", {{"sigma", 3.0}}), "gaussian", sphere->info());
    const std::int64_t budget = 50 * p + 3;  // ends with a partial generation
    const auto o = ga_test::run(*opt, *sphere, noise, budget, 17);
    ASSERT_EQ(o.batches.size(), o.reports.size());
    std::vector<double> parents(o.batches[0].data(), o.batches[0].data() + o.batches[0].size());
    std::sort(parents.begin(), parents.end());
    for (std::size_t g = 0; g < o.batches.size(); ++g) {
      if (g > 0) {
        parents.insert(parents.end(), o.batches[g].data(), o.batches[g].data() + o.batches[g].size());
        std::sort(parents.begin(), parents.end());
        parents.resize(static_cast<std::size_t>(p));
      }
      double sum = 0.0;
      for (double v : parents) sum += v;
      EXPECT_EQ(o.reports[g].believed, parents.front()) << "generation " << g;
      EXPECT_NEAR(o.reports[g].population_mean, sum / static_cast<double>(p), 1e-9 * std::abs(sum)) << g;
      EXPECT_NEAR(o.reports[g].positions_mean, o.batches[g].mean(), 1e-9 * (1 + std::abs(o.batches[g].mean())));
    }
    EXPECT_EQ(o.batches.back().size(), 3);
    ASSERT_EQ(o.result.population_believed.size(), p);
    for (Eigen::Index j = 0; j < p; ++j)
      EXPECT_EQ(o.result.population_believed[j], parents[static_cast<std::size_t>(j)]);
  }
}

TEST(GaBudget, NeverExceededAndSpentExactlyWithPartialGenerations) {
  for (const char* component : {"ga", "ga_min"}) {
    for (const std::int64_t p : {20, 7}) {
      for (const std::int64_t budget : {1, 6, 7, 19, 20, 21, 27, 39, 40, 41, 57, 60, 61, 101, 333}) {
        SCOPED_TRACE(std::string(component) + " P=" + std::to_string(p) + " budget=" + std::to_string(budget));
        const auto o = ga_test::run_on_sphere(component, {{"population_size", p}}, 4, budget, 5);
        EXPECT_EQ(o.used, budget);
        std::int64_t counted = 0;
        for (const auto& b : o.batches) counted += b.size();
        EXPECT_EQ(counted, budget);
        const std::int64_t per_generation = std::string(component) == "ga" ? p : 2 * p;
        const std::int64_t generations = budget <= p ? 0 : (budget - p + per_generation - 1) / per_generation;
        EXPECT_EQ(o.result.iterations, generations);
        ASSERT_EQ(o.reports.size(), static_cast<std::size_t>(generations + 1));
        EXPECT_EQ(o.reports.back().evaluations, budget);
        for (std::size_t g = 0; g < o.reports.size(); ++g) {
          EXPECT_EQ(o.reports[g].iteration, static_cast<std::int64_t>(g));
          EXPECT_LE(o.reports[g].evaluations, budget);
        }
        const std::int64_t parents = std::min(p, budget);
        ASSERT_EQ(o.result.population.cols(), parents);
        ASSERT_EQ(o.result.population_believed.size(), parents);
        EXPECT_TRUE(o.result.population_believed.allFinite());  // unevaluated children never enter
        EXPECT_EQ(o.result.believed, o.result.population_believed[0]);
        EXPECT_EQ(o.result.recommendation, o.result.population.col(0));
        EXPECT_EQ(o.result.population_believed.minCoeff(), o.result.believed);
      }
    }
  }
}

TEST(GaBudget, ZeroBudgetEvaluatesNothing) {
  const auto o = ga_test::run_on_sphere("ga", json::object(), 3, 0, 1);
  EXPECT_EQ(o.used, 0);
  EXPECT_TRUE(o.reports.empty());
  EXPECT_EQ(o.result.population.cols(), 0);
  EXPECT_EQ(o.result.recommendation.size(), 3);
}

// Table 7 of the paper: population 60, pc 0.2, pm 0.15, r 5.0.
const json kRobotSettings = {
    {"population_size", 60}, {"crossover_probability", 0.2}, {"mutation_probability", 0.15}, {"mutation_range", 5.0}};

TEST(GaBounds, UnboundedProblemsAreNotLimitedToTheInitialisationBox) {
  // Optimum at (10, 10, 10), initialisation in [-1, 1]^3, no bounds.
  ga_test::ShiftedSphere problem(3, 10.0, -1.0, 1.0, std::nullopt);
  auto opt = registry().make_optimizer("ga", kRobotSettings);
  noisebench::NoiseStack noise;
  const auto o = ga_test::run(*opt, problem, noise, 3000, 3);
  EXPECT_GT(o.result.recommendation.minCoeff(), 8.0);
  EXPECT_LT(o.result.believed, 1.0);
}

TEST(GaBounds, ChildrenAreClampedIntoTheBox) {
  // Same optimum, but the box [-1, 1]^3 is hard: the best point is its corner.
  ga_test::ShiftedSphere problem(3, 10.0, -1.0, 1.0, noisebench::Box::uniform(3, -1.0, 1.0));
  auto opt = registry().make_optimizer("ga_min", kRobotSettings);
  noisebench::NoiseStack noise;
  const auto o = ga_test::run(*opt, problem, noise, 3000, 3);
  EXPECT_LE(o.result.population.maxCoeff(), 1.0);
  EXPECT_GE(o.result.population.minCoeff(), -1.0);
  EXPECT_EQ(o.result.recommendation, Eigen::VectorXd::Ones(3));  // the clamped corner itself
}

TEST(GaQuality, NoiseFreeSphere30ImprovesTheInitialBestByTwoOrdersOfMagnitude) {
  double log_gain = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto o = ga_test::run_on_sphere("ga", json::object(), 30, 8000, seed);
    ASSERT_FALSE(o.reports.empty());
    ASSERT_EQ(o.reports.front().iteration, 0);
    const double initial = o.reports.front().believed;
    const double final_best = o.result.believed;
    EXPECT_EQ(o.used, 8000);
    EXPECT_GT(final_best, 0.0);
    log_gain += std::log10(initial / final_best) / 5.0;
    RecordProperty("seed" + std::to_string(seed), std::to_string(initial) + " -> " + std::to_string(final_best));
  }
  RecordProperty("mean_log10_gain", std::to_string(log_gain));
  EXPECT_GE(log_gain, 2.0);
}

}  // namespace
