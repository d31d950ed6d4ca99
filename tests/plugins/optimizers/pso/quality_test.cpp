// Known-quality runs and determinism of the PSO family on the real functions
// and gaussian plugins: noise-free sphere-30 solved to 1e-2 at 8000
// evaluations (the 2005 paper's budget), PSOavg beating the standard PSO
// under Gaussian noise (sigma = 5), and bit-identical results for a seed.
#include "pso_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace {

using nlohmann::json;

/// Records the smallest and largest coordinate of every evaluated candidate.
class BoxWatcher final : public noisebench::NoiseModel {
 public:
  BoxWatcher(double* lo, double* hi) : lo_(lo), hi_(hi) {}
  void apply(const noisebench::CandidatesRef& x, noisebench::ValuesRef, noisebench::Rng&) override {
    *lo_ = std::min(*lo_, x.minCoeff());
    *hi_ = std::max(*hi_, x.maxCoeff());
  }

 private:
  double* lo_;
  double* hi_;
};

TEST(PsoQuality, NoiseFreeSphere30ReachesOneHundredthInEverySeed) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    pso_test::Setup s;
    s.seed = seed;
    const auto out = pso_test::run(std::move(s));
    EXPECT_LT(out.true_value, 1e-2) << "seed " << seed;
    EXPECT_EQ(out.result.believed, out.true_value) << "noise-free: believed is the true value";
  }
}

TEST(PsoQuality, PsoAvgBeatsStandardPsoUnderGaussianNoise) {
  double sum_pso = 0, sum_avg = 0;
  const int runs = 10;
  for (int run = 0; run < runs; ++run) {
    for (const std::string opt : {"pso", "pso_avg"}) {
      pso_test::Setup s;
      s.optimizer = opt;
      s.gaussian_sigma = 5.0;
      s.seed = 100 + static_cast<std::uint64_t>(run);
      const auto out = pso_test::run(std::move(s));
      (opt == "pso" ? sum_pso : sum_avg) += out.true_value;
    }
  }
  RecordProperty("pso_mean", std::to_string(sum_pso / runs));
  RecordProperty("pso_avg_mean", std::to_string(sum_avg / runs));
  EXPECT_LT(sum_avg / runs, sum_pso / runs) << "pso " << sum_pso / runs << " pso_avg " << sum_avg / runs;
}

class PsoDeterminism : public ::testing::TestWithParam<std::pair<std::string, json>> {};

TEST_P(PsoDeterminism, SameSeedGivesBitIdenticalResults) {
  auto once = [&](std::uint64_t seed) {
    pso_test::Setup s;
    s.optimizer = GetParam().first;
    s.optimizer_params = GetParam().second;
    s.problem = "rastrigin";
    s.problem_params = {{"dimension", 10}};
    s.gaussian_sigma = 1.0;
    s.budget = 3001;
    s.seed = seed;
    return pso_test::run(std::move(s));
  };
  const auto a = once(7), b = once(7), c = once(8);
  EXPECT_EQ(a.result.recommendation, b.result.recommendation);
  EXPECT_EQ(a.result.believed, b.result.believed);
  EXPECT_EQ(a.result.population, b.result.population);
  EXPECT_EQ(a.result.population_believed, b.result.population_believed);
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  ASSERT_EQ(a.reports.size(), b.reports.size());
  for (std::size_t t = 0; t < a.reports.size(); ++t) {
    EXPECT_EQ(a.reports[t].believed, b.reports[t].believed);
    EXPECT_EQ(a.reports[t].positions_mean, b.reports[t].positions_mean);
  }
  EXPECT_NE(a.result.recommendation, c.result.recommendation) << "another seed gives another run";
}

INSTANTIATE_TEST_SUITE_P(
    Pso, PsoDeterminism,
    ::testing::Values(std::pair<std::string, json>{"pso", nullptr}, std::pair<std::string, json>{"pso_min", nullptr},
                      std::pair<std::string, json>{"pso_avg", nullptr},
                      std::pair<std::string, json>{"pso", {{"topology", "global"}, {"boundary", "reflect"}}},
                      std::pair<std::string, json>{"pso_avg", {{"topology", "von_neumann"}, {"boundary", "clamp"}}},
                      std::pair<std::string, json>{"pso_min", {{"aggregate", "median"}, {"neighbours", 2}}}));

TEST(PsoQuality, EveryTopologyAndBoundaryRuleStaysInsideTheBox) {
  for (const std::string topology : {"ring", "global", "von_neumann"}) {
    for (const std::string boundary : {"clamp", "reflect", "clamp_zero_velocity"}) {
      pso_test::Setup s;
      s.optimizer_params = {{"topology", topology}, {"boundary", boundary}, {"v_init", 1.0}};
      s.problem_params = {{"dimension", 10}, {"lower", -1.0}, {"upper", 2.0}};
      s.budget = 2000;
      double lo = 0, hi = 0;
      s.custom_noise = std::make_unique<BoxWatcher>(&lo, &hi);
      const auto out = pso_test::run(std::move(s));
      EXPECT_GE(lo, -1.0) << topology << " " << boundary;
      EXPECT_LE(hi, 2.0) << topology << " " << boundary;
      EXPECT_LT(lo, -0.99) << "v_init 1 sends particles to the walls";
      EXPECT_LT(out.true_value, 1e-3) << topology << " " << boundary;
    }
  }
}

}  // namespace
