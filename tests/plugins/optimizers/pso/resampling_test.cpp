// pso_er and pso_ocba through the real loader: equal resampling with k = 1 is
// the standard PSO bit for bit, every sample is charged to the budget and
// never one past it, believed values are sample means, OCBA spends nothing
// beyond n0 per position without noise, its extra samples go to the
// candidates that decide the best, parameters are refused outside their
// ranges, fixed seeds reproduce, and small noisy runs reach known quality.
#include "pso_harness.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using noisebench::CandidatesRef;
using noisebench::Rng;
using noisebench::ValuesRef;

/// Logs every evaluated (candidate, observed value) pair; adds nothing.
class Log final : public noisebench::NoiseModel {
 public:
  struct Entry {
    Eigen::VectorXd x;
    double value;
  };
  explicit Log(std::vector<Entry>* log) : log_(log) {}
  void apply(const CandidatesRef& x, ValuesRef values, Rng&) override {
    for (Eigen::Index j = 0; j < values.size(); ++j) log_->push_back({x.col(j), values[j]});
  }

 private:
  std::vector<Entry>* log_;
};

pso_test::Outcome run(const std::string& optimizer, json params, std::int64_t budget, double sigma = 1.0,
                      std::uint64_t seed = 3, const std::string& problem = "sphere", int dimension = 10) {
  pso_test::Setup s;
  s.optimizer = optimizer;
  s.optimizer_params = std::move(params);
  s.problem = problem;
  s.problem_params = {{"dimension", dimension}};
  s.gaussian_sigma = sigma;
  s.budget = budget;
  s.seed = seed;
  return pso_test::run(std::move(s));
}

void expect_identical(const pso_test::Outcome& a, const pso_test::Outcome& b, const std::string& what) {
  EXPECT_EQ(a.result.recommendation, b.result.recommendation) << what;
  EXPECT_EQ(a.result.believed, b.result.believed) << what;
  EXPECT_EQ(a.result.population, b.result.population) << what;
  EXPECT_EQ(a.result.population_believed, b.result.population_believed) << what;
  EXPECT_EQ(a.result.iterations, b.result.iterations) << what;
  EXPECT_EQ(a.result.message, b.result.message) << what;
  EXPECT_EQ(a.used, b.used) << what;
  ASSERT_EQ(a.reports.size(), b.reports.size()) << what;
  for (std::size_t t = 0; t < a.reports.size(); ++t) {
    EXPECT_EQ(a.reports[t].evaluations, b.reports[t].evaluations) << what << " iteration " << t;
    EXPECT_EQ(a.reports[t].believed, b.reports[t].believed) << what << " iteration " << t;
    EXPECT_EQ(a.reports[t].population_mean, b.reports[t].population_mean) << what << " iteration " << t;
    EXPECT_EQ(a.reports[t].positions_mean, b.reports[t].positions_mean) << what << " iteration " << t;
  }
}

// --- pso_er ---------------------------------------------------------------

TEST(PsoEr, OneSampleIsBitIdenticalToTheStandardPso) {
  for (const std::string problem : {"sphere", "rastrigin"}) {
    for (std::int64_t budget : {8000, 3001, 13}) {
      const auto pso = run("pso", nullptr, budget, 5.0, 11, problem, 30);
      const auto er = run("pso_er", {{"samples", 1}}, budget, 5.0, 11, problem, 30);
      expect_identical(pso, er, problem + " budget " + std::to_string(budget));
    }
  }
  // The same holds for the re-evaluating presets: pso_er with k = 1 and
  // pso_min's / pso_avg's settings is pso_min / pso_avg.
  expect_identical(run("pso_min", nullptr, 4000, 1.0),
                   run("pso_er", {{"samples", 1}, {"reevaluate", true}, {"aggregate", "worst"}}, 4000, 1.0), "pso_min");
  expect_identical(run("pso_avg", {{"topology", "global"}}, 4000, 1.0),
                   run("pso_er", {{"samples", 1}, {"reevaluate", true}, {"topology", "global"}}, 4000, 1.0), "pso_avg");
}

TEST(PsoEr, EveryPositionIsEvaluatedKTimesInOneBatchAndEverySampleIsCharged) {
  const auto out = run("pso_er", {{"samples", 5}}, 8000);
  // 20 particles x 5 samples = 100 evaluations per iteration: 80 iterations.
  ASSERT_EQ(out.calls.size(), 80u);
  for (const auto& c : out.calls) {
    EXPECT_EQ(c.asked, 100);
    EXPECT_EQ(c.evaluated, 100);
  }
  ASSERT_EQ(out.reports.size(), 80u);
  for (std::size_t t = 0; t < out.reports.size(); ++t) {
    EXPECT_EQ(out.reports[t].evaluations, 100 * static_cast<std::int64_t>(t + 1));
  }
  EXPECT_EQ(out.result.iterations, 79);
  EXPECT_EQ(out.used, 8000);
}

TEST(PsoEr, BudgetNeverExceededAndFullySpent) {
  for (int k : {1, 2, 3, 5}) {
    for (bool re : {false, true}) {
      for (std::int64_t budget : {0, 1, 4, 19, 20, 59, 60, 61, 99, 100, 101, 399, 1001}) {
        const std::int64_t complete = std::min<std::int64_t>(20, budget / k);
        if (complete == 0 && budget > 0) {
          // Evaluations spent and no particle complete: the run fails rather
          // than recommend a point it never evaluated.
          EXPECT_THROW(run("pso_er", {{"samples", k}, {"reevaluate", re}}, budget), noisebench::EvaluationError)
              << "k " << k << " budget " << budget;
          continue;
        }
        const auto out = run("pso_er", {{"samples", k}, {"reevaluate", re}}, budget);
        EXPECT_EQ(out.used, budget) << "k " << k << " reevaluate " << re << " budget " << budget;
        std::int64_t total = 0;
        for (const auto& c : out.calls) total += c.evaluated;
        EXPECT_EQ(total, budget);
        for (const auto& r : out.reports) EXPECT_LE(r.evaluations, budget);
        // Only particles with all k samples hold personal bests.
        EXPECT_EQ(out.result.population.cols(), complete) << "k " << k << " budget " << budget;
        if (complete > 0) {
          EXPECT_TRUE(out.result.population_believed.allFinite());
        }
      }
    }
  }
}

TEST(PsoEr, BelievedValueIsTheMeanOfTheKSamples) {
  std::vector<Log::Entry> log;
  pso_test::Setup s;
  s.optimizer = "pso_er";
  s.optimizer_params = {{"samples", 4}, {"swarm_size", 10}};
  s.problem_params = {{"dimension", 5}};
  s.gaussian_sigma = 2.0;
  s.custom_noise = std::make_unique<Log>(&log);
  s.budget = 2000;
  const auto out = pso_test::run(std::move(s));
  for (Eigen::Index i = 0; i < out.result.population.cols(); ++i) {
    std::vector<double> samples;
    for (const auto& e : log) {
      if (e.x == out.result.population.col(i)) samples.push_back(e.value);
    }
    ASSERT_EQ(samples.size(), 4u) << "personal best " << i << " evaluated once, 4 samples";
    double sum = 0.0;
    for (double v : samples) sum += v;
    EXPECT_EQ(out.result.population_believed[i], sum / 4.0);
  }
}

// --- pso_ocba -------------------------------------------------------------

TEST(PsoOcba, IterationCostsN0NPlusTheExtraSamplesInIncrements) {
  const auto out = run("pso_ocba", nullptr, 8000, 1.0);
  // Defaults: n0 = 2, 60 extra samples in increments of 5: one batch of 40,
  // then twelve of 5, so 100 evaluations per iteration, 80 iterations.
  ASSERT_EQ(out.calls.size(), 80u * 13u);
  for (std::size_t c = 0; c < out.calls.size(); ++c) {
    EXPECT_EQ(out.calls[c].asked, c % 13 == 0 ? 40 : 5) << "call " << c;
  }
  ASSERT_EQ(out.reports.size(), 80u);
  for (std::size_t t = 0; t < out.reports.size(); ++t) {
    EXPECT_EQ(out.reports[t].iteration, static_cast<std::int64_t>(t));
    EXPECT_EQ(out.reports[t].evaluations, 100 * static_cast<std::int64_t>(t + 1));
  }
  EXPECT_EQ(out.used, 8000);
}

TEST(PsoOcba, WithoutNoiseNoSampleBeyondN0PerPosition) {
  for (const std::string scope : {"swarm", "neighbourhood"}) {
    const auto out = run("pso_ocba", {{"ocba_scope", scope}, {"initial_samples", 3}}, 6000, 0.0);
    // Every variance is 0: OCBA allocates nothing, so an iteration is one
    // batch of n0 N = 60 and the budget buys 100 iterations.
    ASSERT_EQ(out.calls.size(), 100u) << scope;
    for (const auto& c : out.calls) EXPECT_EQ(c.asked, 60) << scope;
    EXPECT_EQ(out.reports.size(), 100u);
    EXPECT_EQ(out.result.believed, out.true_value) << "noise-free: believed is the true value";
  }
  // Without OCBA at the start, iteration 0 costs n0 N only, with noise too.
  const auto plain_start = run("pso_ocba", {{"ocba_at_start", false}}, 1000, 1.0);
  ASSERT_GE(plain_start.reports.size(), 2u);
  EXPECT_EQ(plain_start.reports[0].evaluations, 40);
  EXPECT_EQ(plain_start.reports[1].evaluations, 140);
  // A variance floor makes OCBA treat every candidate as uncertain.
  const auto floored = run("pso_ocba", {{"variance_floor", 1e-6}}, 6000, 0.0);
  EXPECT_EQ(floored.calls.size(), 60u * 13u);
}

TEST(PsoOcba, BudgetNeverExceededAndFullySpent) {
  for (const std::string scope : {"swarm", "neighbourhood"}) {
    for (std::int64_t budget : {0, 1, 39, 40, 41, 99, 100, 101, 137, 1000, 2003}) {
      const auto out = run("pso_ocba", {{"ocba_scope", scope}, {"increment", 7}}, budget);
      EXPECT_EQ(out.used, budget) << scope << " budget " << budget;
      std::int64_t total = 0;
      for (const auto& c : out.calls) {
        EXPECT_LE(c.evaluated, c.asked);
        total += c.evaluated;
      }
      EXPECT_EQ(total, budget);
      for (const auto& r : out.reports) EXPECT_LE(r.evaluations, budget);
      EXPECT_EQ(out.result.population.cols(), std::min<std::int64_t>(20, budget / 2)) << scope << " budget " << budget;
      if (budget >= 2) {
        EXPECT_TRUE(std::isfinite(out.result.believed));
      }
    }
  }
}

/// Counts the evaluations of each distinct point.
std::map<std::vector<double>, int> counts(const std::vector<Log::Entry>& log) {
  std::map<std::vector<double>, int> c;
  for (const auto& e : log) ++c[std::vector<double>(e.x.data(), e.x.data() + e.x.size())];
  return c;
}

TEST(PsoOcba, ExtraSamplesGoToTheCandidatesThatDecideTheBest) {
  // One iteration 0 only: 20 initial positions, 2 samples each, then 60 by OCBA.
  std::vector<Log::Entry> log;
  pso_test::Setup s;
  s.optimizer = "pso_ocba";
  s.problem_params = {{"dimension", 5}};
  s.gaussian_sigma = 3.0;
  s.custom_noise = std::make_unique<Log>(&log);
  s.budget = 100;
  const auto out = pso_test::run(std::move(s));
  const auto c = counts(log);
  ASSERT_EQ(c.size(), 20u);
  std::vector<int> n;
  for (const auto& [x, k] : c) n.push_back(k);
  std::sort(n.begin(), n.end());
  // The recommendation (the best mean) was sampled well above n0 and above the median candidate.
  const auto& rec = out.result.recommendation;
  const int at_best = c.at(std::vector<double>(rec.data(), rec.data() + rec.size()));
  EXPECT_GT(at_best, 2);
  EXPECT_GT(at_best, n[10]);
  EXPECT_GE(n.front(), 2);
  // Its believed value is the mean of all its samples.
  double sum = 0;
  int hits = 0;
  for (const auto& e : log) {
    if (e.x == rec) {
      sum += e.value;
      ++hits;
    }
  }
  EXPECT_EQ(hits, at_best);
  EXPECT_NEAR(out.result.believed, sum / hits, 1e-12);
}

// --- parameters -------------------------------------------------------------

std::string rejection(const std::string& component, const json& params) {
  try {
    pso_test::registry().make_optimizer(component, params);
  } catch (const noisebench::ConfigError& e) {  // schema errors and the plugin's own checks
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "accepted";
}

TEST(PsoResamplingParams, EveryNewParameterRejectedOutsideItsRange) {
  const std::vector<std::pair<json, std::string>> er = {
      {{{"samples", 0}}, "pso_er: samples must be an integer in [1, 1000000], got 0 (at /samples)"},
      {{{"samples", 2.5}}, "pso_er: samples must be an integer in [1, 1000000], got 2.5 (at /samples)"},
      {{{"samples", "5"}}, "pso_er: samples must be an integer in [1, 1000000], got \"5\" (at /samples)"},
      {{{"samples", 1000001}}, "pso_er: samples must be an integer in [1, 1000000], got 1000001 (at /samples)"},
  };
  for (const auto& [p, msg] : er) EXPECT_EQ(rejection("pso_er", p), msg);
  const std::vector<std::pair<json, std::string>> ocba = {
      {{{"initial_samples", 1}},
       "pso_ocba: initial_samples must be an integer in [2, 1000000], got 1 (at /initial_samples)"},
      {{{"extra_samples", -1}},
       "pso_ocba: extra_samples must be an integer in [0, 1000000000], got -1 (at /extra_samples)"},
      {{{"increment", 0}}, "pso_ocba: increment must be an integer in [1, 1000000], got 0 (at /increment)"},
      {{{"increment", 1.5}}, "pso_ocba: increment must be an integer in [1, 1000000], got 1.5 (at /increment)"},
      {{{"ocba_scope", "global"}},
       "pso_ocba: ocba_scope must be one of swarm, neighbourhood, got \"global\" (at /ocba_scope)"},
      {{{"variance_floor", -0.1}},
       "pso_ocba: variance_floor must be a number in [0, 1e+300], got -0.1 (at /variance_floor)"},
      {{{"ocba_at_start", 1}}, "pso_ocba: ocba_at_start must be true or false, got 1 (at /ocba_at_start)"},
      {{{"reevaluate", true}},
       "pso_ocba: reevaluate must be false (OCBA decides which candidates are sampled again), got true"},
      {{{"aggregate", "worst"}}, "pso_ocba: aggregate must be \"mean\" (OCBA compares sample means), got \"worst\""},
  };
  for (const auto& [p, msg] : ocba) EXPECT_EQ(rejection("pso_ocba", p), msg);
  // The new parameters belong to their presets only.
  EXPECT_NE(rejection("pso", {{"samples", 5}}).find("pso: unknown parameter 'samples'"), std::string::npos);
  EXPECT_NE(rejection("pso_er", {{"increment", 5}}).find("pso_er: unknown parameter 'increment'"), std::string::npos);
}

TEST(PsoResamplingParams, SchemasAreThePsoSchemaPlusTheirOwn) {
  const auto& reg = pso_test::registry();
  const json base = reg.get("pso", noisebench::ComponentKind::optimizer).schema.resolve(nullptr, "pso", "", "");
  json er = base;
  er["samples"] = 5;
  EXPECT_EQ(reg.get("pso_er", noisebench::ComponentKind::optimizer).schema.resolve(nullptr, "pso_er", "", ""), er);
  json ocba = base;
  ocba.update({{"initial_samples", 2},
               {"extra_samples", 60},
               {"increment", 5},
               {"ocba_scope", "swarm"},
               {"variance_floor", 0.0},
               {"ocba_at_start", true}});
  EXPECT_EQ(reg.get("pso_ocba", noisebench::ComponentKind::optimizer).schema.resolve(nullptr, "pso_ocba", "", ""),
            ocba);
}

// --- determinism and quality ---------------------------------------------------

class ResamplingDeterminism : public ::testing::TestWithParam<std::pair<std::string, json>> {};

TEST_P(ResamplingDeterminism, SameSeedGivesBitIdenticalResults) {
  const auto& [opt, params] = GetParam();
  const auto a = run(opt, params, 3001, 1.0, 7, "rastrigin");
  const auto b = run(opt, params, 3001, 1.0, 7, "rastrigin");
  const auto c = run(opt, params, 3001, 1.0, 8, "rastrigin");
  expect_identical(a, b, opt);
  EXPECT_NE(a.result.recommendation, c.result.recommendation) << "another seed gives another run";
}

INSTANTIATE_TEST_SUITE_P(
    Pso, ResamplingDeterminism,
    ::testing::Values(std::pair<std::string, json>{"pso_er", nullptr},
                      std::pair<std::string, json>{"pso_er",
                                                   {{"samples", 3}, {"reevaluate", true}, {"aggregate", "median"}}},
                      std::pair<std::string, json>{"pso_ocba", nullptr},
                      std::pair<std::string, json>{"pso_ocba", {{"ocba_scope", "neighbourhood"}, {"neighbours", 2}}},
                      std::pair<std::string, json>{"pso_ocba", {{"topology", "global"}, {"increment", 3}}}));

TEST(ResamplingQuality, NoisySphereReachesKnownQuality) {
  // Sphere-10 under additive Gaussian noise sigma = 1, 8000 evaluations (80
  // iterations of 100): every seed ends below 2 (from about 80 at the start).
  for (const std::string opt : {"pso_er", "pso_ocba"}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto out = run(opt, nullptr, 8000, 1.0, seed);
      EXPECT_LT(out.true_value, 2.0) << opt << " seed " << seed;
    }
  }
}

TEST(ResamplingQuality, ResamplingBeatsTheStandardPsoUnderStrongNoise) {
  // sigma = 5 on sphere-10: mean noise-free value over 10 runs at 8000 evaluations.
  double sum_pso = 0, sum_er = 0, sum_ocba = 0;
  const int runs = 10;
  for (int r = 0; r < runs; ++r) {
    const std::uint64_t seed = 200 + static_cast<std::uint64_t>(r);
    sum_pso += run("pso", nullptr, 8000, 5.0, seed).true_value;
    sum_er += run("pso_er", nullptr, 8000, 5.0, seed).true_value;
    sum_ocba += run("pso_ocba", nullptr, 8000, 5.0, seed).true_value;
  }
  RecordProperty("pso_mean", std::to_string(sum_pso / runs));
  RecordProperty("pso_er_mean", std::to_string(sum_er / runs));
  RecordProperty("pso_ocba_mean", std::to_string(sum_ocba / runs));
  EXPECT_LT(sum_er, sum_pso) << "pso " << sum_pso / runs << " pso_er " << sum_er / runs;
  EXPECT_LT(sum_ocba, sum_pso) << "pso " << sum_pso / runs << " pso_ocba " << sum_ocba / runs;
}

}  // namespace
