#include <noisebench/assessment.hpp>
#include <noisebench/error.hpp>

#include <gtest/gtest.h>

using namespace noisebench;

namespace {

/// An intrinsically noisy problem: value x_0 + U[-0.5, 0.5], maximised.
class NoisyLine final : public Problem {
 public:
  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = 1;
    i.sense = Sense::maximize;
    i.has_true_value = false;
    i.stochastic = true;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) override {
    evaluations += x.cols();
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x(0, j) + rng.uniform(-0.5, 0.5);
  }
  std::int64_t evaluations = 0;
};

class Square final : public Problem {
 public:
  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = 1;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override { evaluate_true(x, out); }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    out = x.row(0).transpose().array().square().matrix();
  }
};

}  // namespace

TEST(Assessment, NoiseFreeValueOfTheRecommendation) {
  Square p;
  OptimizerResult r;
  r.recommendation = Eigen::VectorXd::Constant(1, 3.0);
  Rng rng(1);
  const auto a = assess(p, p.info(), r, AssessmentSpec{}, rng);
  EXPECT_EQ(a.value, 9.0);
  EXPECT_EQ(a.method, "true_value");
}

TEST(Assessment, SelectByReevaluationThenAssess) {
  NoisyLine p;
  OptimizerResult r;
  r.population.resize(1, 3);
  r.population << 0.0, 5.0, 2.0;  // member 1 is clearly best (maximise)
  r.recommendation = r.population.col(0);
  AssessmentSpec spec;
  spec.selection_samples = 5;
  spec.final_samples = 30;
  Rng rng(7);
  const auto a = assess(p, p.info(), r, spec, rng);
  EXPECT_EQ(a.method, "reevaluate");
  EXPECT_EQ(a.selected[0], 5.0);
  EXPECT_EQ(a.evaluations, 3 * 5 + 30);
  EXPECT_EQ(p.evaluations, 3 * 5 + 30);
  EXPECT_NEAR(a.value, 5.0, 0.2);
}

TEST(Assessment, TrueValueModeNeedsANoiseFreeValue) {
  NoisyLine p;
  OptimizerResult r;
  r.recommendation = Eigen::VectorXd::Zero(1);
  AssessmentSpec spec;
  spec.mode = AssessmentSpec::Mode::true_value;
  Rng rng(1);
  EXPECT_THROW(assess(p, p.info(), r, spec, rng), ConfigError);
}
