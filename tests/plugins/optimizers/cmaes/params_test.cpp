// Parameters of cmaes_native and uh_cmaes through the real loader: every
// invalid value rejected with its rule and the value seen, the defaults, the
// strategy constants of the tutorial for n = 10, and an unsuitable problem
// refused before any evaluation.
#include "cmaes.hpp"
#include "cmaes_harness.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace {

using cmaes_test::registry;
using nlohmann::json;

std::string rejection(const std::string& component, const json& params) {
  try {
    registry().make_optimizer(component, params);
  } catch (const noisebench::ParameterError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "accepted";
}

struct BadParam {
  json params;
  std::string message;  // after "<component>: ", before " (at /<name>)"
};

void PrintTo(const BadParam& b, std::ostream* os) { *os << b.params.dump(); }

class CmaesInvalidParam : public ::testing::TestWithParam<BadParam> {};

TEST_P(CmaesInvalidParam, RejectedWithRuleAndValueByBothComponents) {
  for (const std::string component : {"cmaes_native", "uh_cmaes"}) {
    const std::string field = GetParam().params.begin().key();
    EXPECT_EQ(rejection(component, GetParam().params), component + ": " + GetParam().message + " (at /" + field + ")")
        << GetParam().params;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cmaes, CmaesInvalidParam,
    ::testing::Values(
        BadParam{{{"population_size", 1}}, "population_size must be an integer in [2, 1000000], got 1"},
        BadParam{{{"population_size", 0}}, "population_size must be an integer in [2, 1000000], got 0"},
        BadParam{{{"population_size", 4.5}}, "population_size must be an integer in [2, 1000000], got 4.5"},
        BadParam{{{"population_size", "10"}}, "population_size must be an integer in [2, 1000000], got \"10\""},
        BadParam{{{"sigma0", 0}}, "sigma0 must be a number in (0, 10], got 0"},
        BadParam{{{"sigma0", -0.3}}, "sigma0 must be a number in (0, 10], got -0.3"},
        BadParam{{{"sigma0", 11}}, "sigma0 must be a number in (0, 10], got 11"},
        BadParam{{{"initial_mean", "center"}},
                 "initial_mean must be one of uniform, centre, got \"center\"; did you mean 'centre'?"},
        BadParam{{{"boundary", "clamp"}}, "boundary must be one of project, resample, got \"clamp\""},
        BadParam{{{"recommend", "median"}},
                 "recommend must be one of mean, best, got \"median\"; did you mean 'mean'?"},
        BadParam{{{"tol_x", -1e-12}}, "tol_x must be a number >= 0, got -1e-12"},
        BadParam{{{"uncertainty_handling", "yes"}}, "uncertainty_handling must be true or false, got \"yes\""},
        BadParam{{{"reevaluation_rate", -0.1}}, "reevaluation_rate must be a number in [0, 1], got -0.1"},
        BadParam{{{"reevaluation_rate", 1.5}}, "reevaluation_rate must be a number in [0, 1], got 1.5"},
        BadParam{{{"epsilon", -1e-7}}, "epsilon must be a number in [0, 1], got -1e-07"},
        BadParam{{{"epsilon", 2}}, "epsilon must be a number in [0, 1], got 2"},
        BadParam{{{"theta", 0}}, "theta must be a number in (0, 1], got 0"},
        BadParam{{{"theta", 1.2}}, "theta must be a number in (0, 1], got 1.2"},
        BadParam{{{"c_s", 0}}, "c_s must be a number in (0, 1], got 0"},
        BadParam{{{"c_s", 1.01}}, "c_s must be a number in (0, 1], got 1.01"},
        BadParam{{{"alpha_sigma", 1}}, "alpha_sigma must be a number in (1, 10], got 1"},
        BadParam{{{"alpha_sigma", 0.5}}, "alpha_sigma must be a number in (1, 10], got 0.5"},
        BadParam{{{"treatment", "time"}}, "treatment must be one of evaluations, sigma, got \"time\""},
        BadParam{{{"alpha_evaluations", 1}}, "alpha_evaluations must be a number in (1, 10], got 1"},
        BadParam{{{"max_evaluations", 0}}, "max_evaluations must be an integer in [1, 1000000], got 0"}));

TEST(CmaesParams, UnknownParameterSuggestsTheClosestName) {
  EXPECT_EQ(rejection("cmaes_native", {{"sigma_0", 0.2}}),
            "cmaes_native: unknown parameter 'sigma_0'; did you mean 'sigma0'? (at /sigma_0)");
  EXPECT_NE(rejection("uh_cmaes", {{"lambda", 10}}).find("uh_cmaes: unknown parameter 'lambda'"), std::string::npos);
}

TEST(CmaesParams, ComponentsDifferOnlyInUncertaintyHandling) {
  const auto& plain = registry().get("cmaes_native", noisebench::ComponentKind::optimizer).schema;
  const auto& uh = registry().get("uh_cmaes", noisebench::ComponentKind::optimizer).schema;
  const json d = plain.resolve(nullptr, "cmaes_native", "", "");
  EXPECT_EQ(d, (json{{"sigma0", 0.3},
                     {"initial_mean", "uniform"},
                     {"boundary", "project"},
                     {"recommend", "mean"},
                     {"tol_x", 1e-12},
                     {"uncertainty_handling", false},
                     {"epsilon", 1e-7},
                     {"theta", 0.2},
                     {"c_s", 0.3},
                     {"treatment", "evaluations"},
                     {"alpha_evaluations", 1.5},
                     {"max_evaluations", 10}}));
  json expected = d;
  expected["uncertainty_handling"] = true;
  EXPECT_EQ(uh.resolve(nullptr, "uh_cmaes", "", ""), expected);
}

TEST(CmaesParams, TutorialConstantsForDimensionTen) {
  // Hansen's tutorial (arXiv:1604.00772), Table 1, for n = 10: lambda = 10,
  // mu = 5, mu_eff = 3.1672 (weights ln(5.5) - ln i, normalised).
  noisebench::cmaes::Settings s;
  const auto k = noisebench::cmaes::Constants::make(10, s, "cmaes_native");
  EXPECT_EQ(k.lambda, 10);
  EXPECT_EQ(k.mu, 5);
  EXPECT_NEAR(k.weights.sum(), 1.0, 1e-15);
  EXPECT_NEAR(k.weights[0],
              (std::log(5.5) - std::log(1.0)) /
                  (5 * std::log(5.5) - std::log(1.0) - std::log(2.0) - std::log(3.0) - std::log(4.0) - std::log(5.0)),
              1e-15);
  EXPECT_NEAR(k.mu_eff, 3.1673, 1e-4);
  EXPECT_NEAR(k.c_sigma, (k.mu_eff + 2) / (10 + k.mu_eff + 5), 1e-15);
  EXPECT_NEAR(k.d_sigma, 1 + k.c_sigma, 1e-15);  // sqrt((mu_eff - 1) / 11) < 1
  EXPECT_NEAR(k.c_1, 2 / (11.3 * 11.3 + k.mu_eff), 1e-15);
  EXPECT_NEAR(k.c_mu, 2 * (k.mu_eff - 2 + 1 / k.mu_eff) / (144 + k.mu_eff), 1e-15);
  EXPECT_NEAR(k.chi_n, std::sqrt(10.0) * (1 - 1 / 40.0 + 1 / 2100.0), 1e-15);
  EXPECT_NEAR(k.reevaluation_rate, 0.2, 1e-15);  // max(0.1, 2 / lambda)
  EXPECT_NEAR(k.alpha_sigma, 1.1, 1e-15);        // 1 + 2 / (n + 10)
  EXPECT_EQ(noisebench::cmaes::Constants::make(30, s, "x").lambda, 14);
  EXPECT_EQ(noisebench::cmaes::Constants::make(100, s, "x").lambda, 17);
}

/// A problem with neither bounds nor an initialisation box.
class Nowhere final : public noisebench::Problem {
 public:
  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = 3;
    return i;
  }
  void evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out, noisebench::Rng&) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x.col(j).squaredNorm();
  }
};

TEST(CmaesParams, ProblemWithoutBoxIsRefusedBeforeEvaluating) {
  Nowhere problem;
  for (const std::string component : {"cmaes_native", "uh_cmaes"}) {
    auto opt = registry().make_optimizer(component);
    try {
      opt->check(problem.info());
      ADD_FAILURE() << component << " accepted a problem with no box";
    } catch (const noisebench::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()),
                "optimizer '" + component +
                    "': needs a bounded problem or an initialisation box, and this problem has neither (bounds and "
                    "init_box are empty)");
    }
    const auto info = problem.info();
    noisebench::NoiseStack noise;
    noisebench::Rng a(1), b(2), c(3), e(4);
    noisebench::BudgetedObjective objective(problem, info, noise, 100, a, b);
    noisebench::NullObserver observer;
    noisebench::RunContext ctx{c, e, observer};
    EXPECT_THROW(opt->run(objective, ctx), noisebench::Error);
    EXPECT_EQ(objective.used(), 0);
  }
}

TEST(CmaesParams, InfiniteInitialisationBoxIsRefused) {
  noisebench::ProblemInfo info;
  info.dimension = 2;
  info.init_box = noisebench::Box::uniform(2, -std::numeric_limits<double>::infinity(), 1.0);
  auto opt = registry().make_optimizer("cmaes_native");
  try {
    opt->check(info);
    ADD_FAILURE() << "accepted an infinite box";
  } catch (const noisebench::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "optimizer 'cmaes_native': needs a finite initialisation box with lower <= upper, got [-inf, 1] in "
              "dimension 0");
  }
}

}  // namespace
