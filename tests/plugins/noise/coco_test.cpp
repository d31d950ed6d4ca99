// COCO's bbob-noisy models: distributions, presets (moderate, severe, with
// the dimension-dependent alpha of coco_uniform) and the f_opt / 1e-8 rules.
#include "noise_support.hpp"

using namespace noise_test;
using nlohmann::json;

namespace {

constexpr double kN = 1e5;
constexpr double kOffset = 1.01e-8;

json custom(json p) {
  p["level"] = "custom";
  return p;
}

TEST(CocoGaussian, LogOfRatioIsNormalWithSdBeta) {
  for (const auto& [params, beta] :
       {std::pair{json{{"level", "moderate"}}, 0.01}, std::pair{json{{"level", "severe"}}, 1.0},
        std::pair{custom({{"beta", 0.3}}), 0.3}}) {
    const double f = 4.0;
    auto m = make("coco_gaussian", params, info(10, 0.0));
    const Eigen::VectorXd v = observe(*m, f);
    const Eigen::VectorXd z = ((v.array() - kOffset) / f).log().matrix();
    EXPECT_NEAR(mean(z), 0.0, 5 * beta / std::sqrt(kN)) << params.dump();
    EXPECT_NEAR(std::sqrt(variance(z)), beta, 0.02 * beta) << params.dump();
    EXPECT_NEAR(quantile(z, 0.975), 1.959964 * beta, 0.03 * beta) << params.dump();
  }
}

TEST(CocoGaussian, AppliesToTheDistanceFromTheKnownOptimum) {
  // f_opt = -3, f = 2: g = 5 is perturbed, then f_opt is added back.
  auto m = make("coco_gaussian", custom({{"beta", 0.5}}), info(10, -3.0));
  const Eigen::VectorXd v = observe(*m, 2.0);
  const Eigen::VectorXd z = ((v.array() + 3.0 - kOffset) / 5.0).log().matrix();
  EXPECT_NEAR(mean(z), 0.0, 5 * 0.5 / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(variance(z)), 0.5, 0.01);
  EXPECT_TRUE((v.array() > -3.0).all()) << "log-normal noise never crosses the optimum";
}

TEST(CocoGaussian, WithoutAKnownOptimumAppliesToFDirectly) {
  auto m = make("coco_gaussian", custom({{"beta", 0.5}}), info(10, std::nullopt));
  const Eigen::VectorXd v = observe(*m, 2.0);
  const Eigen::VectorXd z = ((v.array() - kOffset) / 2.0).log().matrix();
  EXPECT_NEAR(std::sqrt(variance(z)), 0.5, 0.01);
}

TEST(CocoModels, ValuesWithin1e8OfTheOptimumAreNoiseFreeAndDrawNothing) {
  for (const char* name : {"coco_gaussian", "coco_uniform", "coco_cauchy"}) {
    auto m = make(name, {{"level", "severe"}}, info(10, 1.0));
    noisebench::Rng rng(9), fresh(9);
    Eigen::MatrixXd x(1, 4);
    Eigen::VectorXd v(4);
    v << 1.0, 1.0 + 0.5e-8, 0.5, -7.0;  // at, just above, and below the optimum
    const Eigen::VectorXd before = v;
    m->apply(x, v, rng);
    EXPECT_EQ(v, before) << name;
    EXPECT_EQ(rng.next_u64(), fresh.next_u64()) << name;
  }
}

TEST(CocoModels, PerturbedValuesCarryTheOffset) {
  // With beta = 0.01 the Gaussian factor is within 1e-1 of 1 for every draw; at
  // g = 1e-8 the noisy value is about 1e-8 + 1.01e-8, never g itself.
  auto m = make("coco_gaussian", {{"level", "moderate"}}, info(10, 0.0));
  const Eigen::VectorXd v = observe(*m, 1e-8, 1000);
  EXPECT_TRUE((v.array() > 1.8e-8).all() && (v.array() < 2.2e-8).all());
}

TEST(CocoModels, MaximisationIsMirroredAroundTheOptimum) {
  // Maximising with f_opt = 1: g = 1 - f = 0.5 is perturbed and subtracted.
  auto m = make("coco_gaussian", custom({{"beta", 0.4}}), info(10, 1.0, noisebench::Sense::maximize));
  const Eigen::VectorXd v = observe(*m, 0.5);
  const Eigen::VectorXd z = ((1.0 - v.array() - kOffset) / 0.5).log().matrix();
  EXPECT_NEAR(mean(z), 0.0, 5 * 0.4 / std::sqrt(kN));
  EXPECT_NEAR(std::sqrt(variance(z)), 0.4, 0.01);
  EXPECT_TRUE((v.array() < 1.0).all());
}

TEST(CocoUniform, LogMomentsMatchTheory) {
  // f = 1 < 1e9: log(obs) = beta log U1 + alpha U2 log(1e9 / (1 + 1e-99)),
  // mean -beta + alpha L / 2, variance beta^2 + alpha^2 L^2 / 12 with L = ln 1e9.
  const double L = std::log(1e9);
  for (int d : {2, 10, 40}) {
    auto m = make("coco_uniform", {{"level", "severe"}}, info(d, 0.0));
    const double alpha = 0.49 + 1.0 / d, beta = 1.0;
    const Eigen::VectorXd z = (observe(*m, 1.0).array() - kOffset).log().matrix();
    const double var = beta * beta + alpha * alpha * L * L / 12.0;
    EXPECT_NEAR(mean(z), -beta + alpha * L / 2.0, 5 * std::sqrt(var / kN)) << "D " << d;
    EXPECT_NEAR(variance(z), var, 0.03 * var) << "D " << d;
  }
}

TEST(CocoUniform, ModeratePresetScalesWithDimension) {
  const double L = std::log(1e9);
  for (int d : {2, 20}) {
    auto m = make("coco_uniform", {{"level", "moderate"}}, info(d, 0.0));
    const double alpha = 0.01 * (0.49 + 1.0 / d), beta = 0.01;
    const Eigen::VectorXd z = (observe(*m, 1.0).array() - kOffset).log().matrix();
    const double var = beta * beta + alpha * alpha * L * L / 12.0;
    EXPECT_NEAR(mean(z), -beta + alpha * L / 2.0, 5 * std::sqrt(var / kN)) << "D " << d;
    EXPECT_NEAR(variance(z), var, 0.03 * var) << "D " << d;
  }
}

TEST(CocoUniform, AboveTheScaleOnlyTheUniformFactorActs) {
  // g = 1e10 > 1e9: the max(1, ...) factor is 1, so obs = g U^beta: log(obs/g) = beta log U.
  auto m = make("coco_uniform", custom({{"alpha", 0.5}, {"beta", 2.0}}), info(10, 0.0));
  const Eigen::VectorXd z = ((observe(*m, 1e10).array() - kOffset) / 1e10).log().matrix();
  EXPECT_NEAR(mean(z), -2.0, 5 * 2.0 / std::sqrt(kN));
  EXPECT_NEAR(variance(z), 4.0, 0.03 * 4.0);
  EXPECT_TRUE((z.array() <= 0.0).all());
}

TEST(CocoCauchy, OutlierRateIsPAndMedianIsTheShift) {
  for (const auto& [params, alpha, p] :
       {std::tuple{json{{"level", "moderate"}}, 0.01, 0.05}, std::tuple{json{{"level", "severe"}}, 1.0, 0.2},
        std::tuple{custom({{"alpha", 0.1}, {"p", 0.4}}), 0.1, 0.4}}) {
    const double f = 2.0;
    auto m = make("coco_cauchy", params, info(10, 0.0));
    const Eigen::VectorXd v = observe(*m, f);
    const double shifted = f + alpha * 1000.0 + kOffset;
    EXPECT_NEAR(fraction(v, [&](double y) { return y != shifted; }), p, rate_tolerance(p)) << params.dump();
    EXPECT_DOUBLE_EQ(quantile(v, 0.5), shifted) << params.dump();
    // The Cauchy part is cut at zero: never below f + offset.
    EXPECT_TRUE((v.array() >= f + kOffset).all()) << params.dump();
  }
}

TEST(CocoCauchy, OutliersFollowAStandardCauchy) {
  // Among outliers, (obs - f - offset) / alpha - 1000 is Cauchy (cut at -1000):
  // its quartiles are -1 and 1.
  auto m = make("coco_cauchy", custom({{"alpha", 1.0}, {"p", 1.0}}), info(10, 0.0));
  const Eigen::VectorXd c = (observe(*m, 5.0).array() - 5.0 - kOffset - 1000.0).matrix();
  EXPECT_NEAR(quantile(c, 0.25), -1.0, 0.04);
  EXPECT_NEAR(quantile(c, 0.75), 1.0, 0.04);
  EXPECT_NEAR(quantile(c, 0.5), 0.0, 0.02);
}

TEST(CocoCauchy, PZeroIsADeterministicShift) {
  auto m = make("coco_cauchy", custom({{"alpha", 0.5}, {"p", 0.0}}), info(10, 0.0));
  noisebench::Rng rng(4), fresh(4);
  Eigen::MatrixXd x(1, 3);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(3, 2.0);
  m->apply(x, v, rng);
  EXPECT_TRUE((v.array() == 2.0 + 500.0 + kOffset).all());
  EXPECT_EQ(rng.next_u64(), fresh.next_u64());
}

}  // namespace
