// Re-evaluation of personal bests: a lucky evaluation holds the standard PSO
// but not PSOmin / PSOavg; a personal best's believed value is exactly core's
// Aggregation over its evaluations since it became the personal best; an
// unbounded problem is not limited to its initialisation box.
#include "pso_harness.hpp"

#include <noisebench/aggregation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using noisebench::CandidatesRef;
using noisebench::Rng;
using noisebench::ValuesRef;

/// Subtracts 1000 from one evaluation: column 0 of the very first batch
/// (particle 0's initial position). Every other evaluation is exact.
class LuckyOnce final : public noisebench::NoiseModel {
 public:
  explicit LuckyOnce(Eigen::VectorXd* lucky_x) : lucky_x_(lucky_x) {}
  void apply(const CandidatesRef& x, ValuesRef values, Rng&) override {
    if (done_) return;
    done_ = true;
    values[0] -= 1000.0;
    *lucky_x_ = x.col(0);
  }

 private:
  Eigen::VectorXd* lucky_x_;
  bool done_ = false;
};

/// Multiplies the k-th evaluation by 1 + 0.5 sin(0.7 k): deterministic,
/// positive, different at every call; logs every (candidate, observed value).
class Wobble final : public noisebench::NoiseModel {
 public:
  struct Entry {
    Eigen::VectorXd x;
    double value;
  };
  explicit Wobble(std::vector<Entry>* log) : log_(log) {}
  void apply(const CandidatesRef& x, ValuesRef values, Rng&) override {
    for (Eigen::Index j = 0; j < values.size(); ++j) {
      values[j] *= 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(k_++));
      log_->push_back({x.col(j), values[j]});
    }
  }

 private:
  std::vector<Entry>* log_;
  long k_ = 0;
};

/// sum (x_i - shift)^2 with no bounds, initialised in [-5, 5]^d.
class UnboundedSphere final : public noisebench::Problem {
 public:
  UnboundedSphere(int d, double shift) : d_(d), shift_(shift) {}
  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = d_;
    i.init_box = noisebench::Box::uniform(d_, -5.0, 5.0);
    i.optimum = 0.0;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override { evaluate_true(x, out); }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = (x.col(j).array() - shift_).square().sum();
  }

 private:
  int d_;
  double shift_;
};

pso_test::Outcome run_lucky(const std::string& optimizer, Eigen::VectorXd& lucky_x) {
  pso_test::Setup s;
  s.optimizer = optimizer;
  s.custom_noise = std::make_unique<LuckyOnce>(&lucky_x);
  s.budget = 8000;
  return pso_test::run(std::move(s));
}

double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

TEST(PsoReevaluation, StandardPsoKeepsTheLuckyPersonalBest) {
  Eigen::VectorXd lucky;
  const auto out = run_lucky("pso", lucky);
  ASSERT_EQ(lucky.size(), 30);
  // Believed values are never refreshed: the lucky point wins every iteration.
  EXPECT_EQ(out.result.recommendation, lucky);
  EXPECT_DOUBLE_EQ(out.result.believed, sphere(lucky) - 1000.0);
  for (const auto& r : out.reports) EXPECT_EQ(r.recommendation, lucky) << "iteration " << r.iteration;
  EXPECT_GT(out.true_value, 10.0);  // a random initial point of sphere-30
}

TEST(PsoReevaluation, PsoMinCorrectsTheLuckyPersonalBestAtOnce) {
  Eigen::VectorXd lucky;
  const auto out = run_lucky("pso_min", lucky);
  ASSERT_GE(out.reports.size(), 2u);
  EXPECT_EQ(out.reports[0].recommendation, lucky);
  // Iteration 2 re-evaluated it exactly: worst(f - 1000, f) = f.
  EXPECT_GT(out.reports[1].believed, 0.0);
  EXPECT_NE(out.result.recommendation, lucky);
  // Half the iterations of the standard PSO, but far from the lucky start.
  EXPECT_LT(out.true_value, 1.0);
  EXPECT_NEAR(out.result.believed, out.true_value, 1e-12);  // noise-free afterwards
}

TEST(PsoReevaluation, PsoAvgCorrectsTheLuckyPersonalBestOverTime) {
  Eigen::VectorXd lucky;
  const auto out = run_lucky("pso_avg", lucky);
  ASSERT_GE(out.reports.size(), 2u);
  // Mean of (f - 1000, f): still lucky after one re-evaluation, but diluted.
  EXPECT_DOUBLE_EQ(out.reports[1].believed, 0.5 * ((sphere(lucky) - 1000.0) + sphere(lucky)));
  EXPECT_NE(out.result.recommendation, lucky);
  EXPECT_LT(out.true_value, 1.0);
  EXPECT_GE(out.result.believed, 0.0);
}

class PsoHistory : public ::testing::TestWithParam<json> {};

TEST_P(PsoHistory, BelievedValueIsTheAggregateSinceBecomingPersonalBest) {
  const auto agg = noisebench::Aggregation::parse(GetParam());
  int replaced = 0, reevaluated = 0;
  // Several budgets: each ends the run at another moment of the histories.
  for (std::int64_t budget : {310, 620, 930, 1240, 1550, 2000}) {
    std::vector<Wobble::Entry> log;
    pso_test::Setup s;
    s.optimizer = "pso";
    s.optimizer_params = {{"reevaluate", true}, {"aggregate", GetParam()}, {"swarm_size", 10}};
    s.custom_problem = std::make_unique<UnboundedSphere>(5, 1.0);
    s.custom_noise = std::make_unique<Wobble>(&log);
    s.budget = budget;
    const auto out = pso_test::run(std::move(s));

    const auto& pop = out.result.population;
    ASSERT_EQ(pop.cols(), 10);
    for (Eigen::Index i = 0; i < pop.cols(); ++i) {
      std::vector<double> history;
      for (const auto& e : log) {
        if (e.x == pop.col(i)) history.push_back(e.value);
      }
      ASSERT_FALSE(history.empty());
      const Eigen::Map<const Eigen::VectorXd> h(history.data(), static_cast<Eigen::Index>(history.size()));
      EXPECT_EQ(out.result.population_believed[i], agg.combine(h, noisebench::Sense::minimize))
          << "personal best " << i << " with " << history.size() << " evaluations, budget " << budget;
      // Fewer evaluations than iterations 0..iterations: a history started after iteration 0.
      if (static_cast<std::int64_t>(history.size()) <= out.result.iterations) ++replaced;
      if (history.size() > 1) ++reevaluated;
    }
  }
  // Both paths were exercised: fresh histories after replacement, and long ones.
  EXPECT_GT(replaced, 0);
  EXPECT_GT(reevaluated, 0);
}

INSTANTIATE_TEST_SUITE_P(Pso, PsoHistory,
                         ::testing::Values(json("worst"), json("best"), json("mean"), json("median"),
                                           json{{"power", 2.0}}, json{{"power", 0.0}}, json{{"power", "-inf"}}));

TEST(PsoReevaluation, StandardBelievedValueIsTheObservedValueThatWon) {
  std::vector<Wobble::Entry> log;
  pso_test::Setup s;
  s.optimizer_params = {{"swarm_size", 10}};
  s.custom_problem = std::make_unique<UnboundedSphere>(5, 1.0);
  s.custom_noise = std::make_unique<Wobble>(&log);
  s.budget = 1000;
  const auto out = pso_test::run(std::move(s));
  for (Eigen::Index i = 0; i < out.result.population.cols(); ++i) {
    int hits = 0;
    for (const auto& e : log) {
      if (e.x != out.result.population.col(i)) continue;
      ++hits;
      EXPECT_EQ(e.value, out.result.population_believed[i]);
    }
    EXPECT_EQ(hits, 1) << "a standard PSO evaluates a personal best once";
  }
}

TEST(PsoReevaluation, UnboundedProblemIsNotLimitedToItsInitialisationBox) {
  // The optimum (40, ..., 40) lies far outside the initialisation box [-5, 5]^d.
  pso_test::Setup s;
  s.optimizer_params = {{"topology", "global"}};
  s.custom_problem = std::make_unique<UnboundedSphere>(5, 40.0);
  s.budget = 4000;
  const auto out = pso_test::run(std::move(s));
  EXPECT_GT(out.result.recommendation.minCoeff(), 30.0) << out.result.recommendation.transpose();
}

}  // namespace
