// Runs of the nlopt component: every accepted algorithm on the sphere, the
// budget under algorithms that overshoot maxeval, sense, unbounded problems,
// the starting point, the trace, and the recommendation under noise.
#include "nlopt_harness.hpp"

#include <noisebench/evaluation.hpp>

#include <nlopt.hpp>

#include <algorithm>

namespace {

using nbtest::make;
using nbtest::Sphere;

std::vector<std::string> accepted_names() {
  std::vector<std::string> out;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    const auto a = static_cast<nlopt_algorithm>(i);
    const std::string name = nlopt_algorithm_to_string(a);
    if ((name.rfind("GN_", 0) == 0 || name.rfind("LN_", 0) == 0) &&
        std::string(nlopt_algorithm_name(a)).find("NOT COMPILED") == std::string::npos) {
      out.push_back(name);
    }
  }
  return out;
}

class EveryAlgorithm : public ::testing::TestWithParam<std::string> {};

// Noise-free sphere-10, budget 1500: within the budget, better than the
// first point evaluated, and the trace and the result agree with what was
// evaluated.
TEST_P(EveryAlgorithm, ImprovesOnTheSphereWithinItsBudget) {
  constexpr int kD = 10;
  constexpr std::int64_t kBudget = 1500;
  Sphere sphere(kD);
  // A random start: the centre of the box is already a good point here.
  const auto opt = make({{"algorithm", GetParam()}, {"start", "random"}});
  const auto out = nbtest::run(*opt, sphere, kBudget);
  ASSERT_GT(out.used, 0);
  EXPECT_LE(out.used, kBudget);
  ASSERT_EQ(out.result.recommendation.size(), kD);
  const double truth = nbtest::sphere_value(out.result.recommendation);
  // Every algorithm evaluates the start first (DIRECT: the box's centre).
  EXPECT_LT(truth, out.observed.front()) << out.result.message;
  if (GetParam().rfind("LN_", 0) == 0) {
    EXPECT_LT(truth, 0.5 * out.observed.front()) << out.result.message;
  }
  // Noise-free: the believed value is the value of the recommendation.
  EXPECT_EQ(out.result.believed, truth);
  // The recommendation is the best point evaluated.
  EXPECT_EQ(out.result.believed, *std::min_element(out.observed.begin(), out.observed.end()));
  // Trace: iteration = evaluations, ending at the last evaluation, never worse.
  ASSERT_FALSE(out.reports.empty());
  EXPECT_EQ(out.reports.back().evaluations, out.used);
  for (std::size_t i = 0; i < out.reports.size(); ++i) {
    EXPECT_EQ(out.reports[i].iteration, out.reports[i].evaluations);
    if (i > 0) {
      EXPECT_LE(out.reports[i].believed, out.reports[i - 1].believed);
    }
  }
  EXPECT_EQ(out.result.iterations, out.used);
  EXPECT_FALSE(out.result.message.empty());
}

INSTANTIATE_TEST_SUITE_P(Nlopt, EveryAlgorithm, ::testing::ValuesIn(accepted_names()),
                         [](const auto& info) { return info.param; });

// Algorithms that evaluate a whole iteration before checking maxeval (DIRECT
// divides every potentially optimal box, MLSL runs local searches): the
// BudgetedObjective counts every evaluation and the budget still holds.
TEST(NloptBudget, NeverExceededByAlgorithmsThatOvershootMaxeval) {
  for (const char* a : {"GN_DIRECT", "GN_DIRECT_L", "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L", "GN_MLSL", "GN_MLSL_LDS",
                        "GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "LN_COBYLA", "LN_PRAXIS"}) {
    for (const std::int64_t budget : {1, 7, 37, 101, 555}) {
      Sphere sphere(6);
      const auto opt = make({{"algorithm", a}});
      const auto out = nbtest::run(*opt, sphere, budget);
      EXPECT_LE(out.used, budget) << a;
      EXPECT_EQ(static_cast<std::int64_t>(out.observed.size()), out.used) << a;
      // The global ones do not converge within 555 evaluations in 6-D.
      if (a[0] == 'G') {
        EXPECT_EQ(out.used, budget) << a << ": " << out.result.message;
      }
      EXPECT_EQ(out.result.believed, *std::min_element(out.observed.begin(), out.observed.end())) << a;
    }
  }
}

TEST(NloptBudget, AnEmptyBudgetEvaluatesNothing) {
  Sphere sphere(3);
  const auto opt = make({{"algorithm", "LN_SBPLX"}});
  const auto out = nbtest::run(*opt, sphere, 0);
  EXPECT_EQ(out.used, 0);
  EXPECT_EQ(out.result.recommendation, Eigen::VectorXd::Zero(3));
  EXPECT_TRUE(std::isnan(out.result.believed));
}

// A failing evaluation ends the run through the Objective's status; the
// plugin force-stops NLopt and still returns its best point.
class FailAfter final : public noisebench::NoiseModel {
 public:
  explicit FailAfter(int n) : left_(n) {}
  void apply(const noisebench::CandidatesRef&, noisebench::ValuesRef, noisebench::Rng&) override {
    if (left_-- <= 0) throw noisebench::EvaluationError("boom");
  }

 private:
  int left_;
};

TEST(NloptBudget, FailedEvaluationStopsTheRun) {
  Sphere sphere(4);
  const auto info = sphere.info();
  noisebench::NoiseStack noise;
  noise.push(std::make_unique<FailAfter>(50), "fail", info);
  noisebench::Rng r1(1), r2(2), r3(3), r4(4);
  noisebench::BudgetedObjective objective(sphere, info, noise, 1000, r1, r2);
  noisebench::NullObserver observer;
  noisebench::RunContext ctx{r3, r4, observer};
  const auto opt = make({{"algorithm", "GN_DIRECT_L"}});
  const auto result = opt->run(objective, ctx);
  EXPECT_TRUE(objective.failed());
  EXPECT_EQ(objective.used(), 50);
  EXPECT_EQ(result.message, "stopped: an evaluation failed");
  EXPECT_TRUE(std::isfinite(result.believed));
}

// Maximising -f is minimising f: the same points, the values negated.
TEST(NloptSense, MaximisationMirrorsMinimisation) {
  for (const char* a : {"LN_SBPLX", "GN_CRS2_LM", "GN_DIRECT_L"}) {
    Sphere lo(5), hi(5, Sphere::Kind::maximise);
    const auto opt = make({{"algorithm", a}});
    const auto min_run = nbtest::run(*opt, lo, 800);
    const auto max_run = nbtest::run(*opt, hi, 800);
    EXPECT_TRUE(nbtest::same_bits(min_run.result.recommendation, max_run.result.recommendation)) << a;
    EXPECT_EQ(max_run.result.believed, -min_run.result.believed) << a;
    EXPECT_EQ(max_run.result.believed, *std::max_element(max_run.observed.begin(), max_run.observed.end())) << a;
    EXPECT_EQ(max_run.reports.back().believed, max_run.result.believed) << a;
  }
}

// Unbounded problems: global algorithms search the initialisation box only;
// local algorithms may leave it (here the optimum lies 10 outside it).
TEST(NloptUnbounded, GlobalAlgorithmsStayInTheInitialisationBox) {
  for (const char* a : {"GN_CRS2_LM", "GN_DIRECT_L", "GN_ISRES", "GN_MLSL_LDS"}) {
    Sphere far(4, Sphere::Kind::unbounded, true);
    const auto opt = make({{"algorithm", a}});
    const auto out = nbtest::run(*opt, far, 600);
    EXPECT_LE(far.max_abs(), 2.0) << a;
    EXPECT_EQ(out.used, 600) << a;
  }
}

TEST(NloptUnbounded, LocalAlgorithmsLeaveTheBox) {
  for (const char* a : {"LN_SBPLX", "LN_NELDERMEAD", "LN_PRAXIS", "LN_NEWUOA"}) {
    Sphere far(4, Sphere::Kind::unbounded, true);
    const auto opt = make({{"algorithm", a}});
    const auto out = nbtest::run(*opt, far, 3000);
    EXPECT_GT(far.max_abs(), 5.0) << a;
    EXPECT_LT(out.result.believed, 1e-3) << a << ": " << out.result.message;
  }
}

TEST(NloptStart, CenterOrRandomPointOfTheBox) {
  Sphere centred(5);
  nbtest::run(*make({{"algorithm", "LN_SBPLX"}}), centred, 10);
  EXPECT_EQ(centred.first(), Eigen::VectorXd::Zero(5));

  Sphere a(5), b(5), c(5);
  const auto opt = make({{"algorithm", "LN_SBPLX"}, {"start", "random"}});
  nbtest::run(*opt, a, 10, 0);
  nbtest::run(*opt, b, 10, 0);
  nbtest::run(*opt, c, 10, 1);
  EXPECT_TRUE(nbtest::same_bits(a.first(), b.first()));
  EXPECT_FALSE(nbtest::same_bits(a.first(), c.first()));
  EXPECT_LE(a.first().cwiseAbs().maxCoeff(), 5.12);
  EXPECT_GT(a.first().cwiseAbs().maxCoeff(), 0.0);
}

TEST(NloptTrace, ReportEveryThinsTheTrace) {
  Sphere sphere(3);
  const auto out = nbtest::run(*make({{"algorithm", "LN_NELDERMEAD"}, {"report_every", 25}}), sphere, 230);
  ASSERT_EQ(out.reports.size(), 10u);  // 25, 50, ..., 225, then the final 230
  EXPECT_EQ(out.reports[0].evaluations, 25);
  EXPECT_EQ(out.reports.back().evaluations, 230);
}

// Under noise NLopt believes its luckiest observation; after the forced stop
// it returns exactly that point (checked against every observation).
TEST(NloptNoise, RecommendationIsTheBestObservationAfterForcedStop) {
  for (const auto& a : accepted_names()) {
    Sphere sphere(4);
    const auto out = nbtest::run(*make({{"algorithm", a}}), sphere, 400, 3, 0.5);
    ASSERT_FALSE(out.observed.empty()) << a;
    const auto best = std::min_element(out.observed.begin(), out.observed.end());
    EXPECT_EQ(out.result.believed, *best) << a;
    const auto at = static_cast<std::size_t>(best - out.observed.begin());
    EXPECT_TRUE(nbtest::same_bits(out.result.recommendation, out.points[at])) << a;
  }
}

}  // namespace
