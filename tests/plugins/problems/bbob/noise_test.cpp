// bbob_noisy's noise: for each family, the distribution of
// evaluate(x) - evaluate_true(x) over 10^4 draws at a fixed x matches COCO's
// definition; the boundary penalty; the 2009 rule; bit-exact seeds.
#include "problems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

using noisebench::bbob::BbobNoisyProblem;

namespace {

constexpr int kDraws = 10000;
constexpr double kOffset = 1.01e-8;

/// kDraws observations of one point (one batch of identical columns).
std::vector<double> draws(BbobNoisyProblem& p, const Eigen::VectorXd& x, std::uint64_t seed, double* f_true) {
  Eigen::MatrixXd batch = x.replicate(1, kDraws);
  Eigen::VectorXd obs(kDraws), truth(kDraws);
  noisebench::Rng rng(seed);
  p.evaluate(batch, obs, rng);
  p.evaluate_true(batch, truth);
  *f_true = truth[0];
  EXPECT_TRUE((truth.array() == truth[0]).all());
  return {obs.data(), obs.data() + obs.size()};
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double a : v) s += a;
  return s / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double a : v) s += (a - m) * (a - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

const Eigen::VectorXd kX = Eigen::VectorXd::LinSpaced(5, -2.0, 3.0);  // inside [-5, 5]^5

TEST(BbobNoisyNoise, GaussianIsLogNormalWithSdBeta) {
  for (const auto& [id, beta] : {std::pair{101, 0.01}, {104, 0.01}, {107, 1.0}, {116, 1.0}, {128, 1.0}}) {
    BbobNoisyProblem p(id, 1, 5);
    double f = 0.0;
    const auto obs = draws(p, kX, 11, &f);
    const double g = f - p.function().f_opt();
    ASSERT_GT(g, 1e-3);
    std::vector<double> z;
    for (double o : obs) z.push_back(std::log((o - p.function().f_opt() - kOffset) / g));
    EXPECT_NEAR(mean(z), 0.0, 5 * beta / std::sqrt(kDraws)) << id;
    EXPECT_NEAR(sd(z), beta, 0.03 * beta) << id;
    EXPECT_NEAR(quantile(z, 0.975), 1.959964 * beta, 0.06 * beta) << id;
  }
}

TEST(BbobNoisyNoise, UniformMatchesTheMomentsOfItsLogRatio) {
  // log((obs - f_opt - 1.01e-8) / g) = beta log U1 + alpha U2 log(1e9 / g) when g < 1e9:
  // mean -beta + alpha L / 2, variance beta^2 + alpha^2 L^2 / 12 with L = log(1e9 / g).
  for (const auto& [id, severe] : {std::pair{102, false}, {105, false}, {108, true}, {114, true}, {129, true}}) {
    BbobNoisyProblem p(id, 2, 5);
    double f = 0.0;
    const auto obs = draws(p, kX, 12, &f);
    const double g = f - p.function().f_opt();
    ASSERT_GT(g, 1e-3);
    ASSERT_LT(g, 1e9);
    const double alpha = severe ? 0.49 + 1.0 / 5 : 0.01 * (0.49 + 1.0 / 5);
    const double beta = severe ? 1.0 : 0.01;
    const double L = std::log(1e9 / (g + 1e-99));
    std::vector<double> z;
    for (double o : obs) z.push_back(std::log((o - p.function().f_opt() - kOffset) / g));
    const double m = -beta + alpha * L / 2, s = std::sqrt(beta * beta + alpha * alpha * L * L / 12);
    EXPECT_NEAR(mean(z), m, 5 * s / std::sqrt(kDraws)) << id;
    EXPECT_NEAR(sd(z), s, 0.03 * s) << id;
  }
}

TEST(BbobNoisyNoise, CauchyIsAShiftOf1000AlphaWithAFractionPOfCauchyOutliers) {
  for (const auto& [id, alpha, prob] :
       {std::tuple{103, 0.01, 0.05}, {106, 0.01, 0.05}, {109, 1.0, 0.2}, {121, 1.0, 0.2}, {130, 1.0, 0.2}}) {
    BbobNoisyProblem p(id, 3, 5);
    double f = 0.0;
    const auto obs = draws(p, kX, 13, &f);
    std::vector<double> outliers;
    for (double o : obs) {
      const double c = (o - f - kOffset) / alpha - 1000.0;  // 1{U<p} N1/|N2|, clipped at -1000
      if (std::abs(c) > 1e-6 * 1000.0) outliers.push_back(c);
    }
    const double frac = static_cast<double>(outliers.size()) / kDraws;
    EXPECT_NEAR(frac, prob, 5 * std::sqrt(prob * (1 - prob) / kDraws)) << id;
    // Standard Cauchy: median 0, quartiles -1 and +1 (density 1/pi and 1/(2 pi) there);
    // tolerances of 4 standard errors of the sample quantiles.
    const double n = static_cast<double>(outliers.size());
    const double pi = std::numbers::pi;
    EXPECT_NEAR(quantile(outliers, 0.5), 0.0, 4 * std::sqrt(0.25 / n) * pi) << id;
    EXPECT_NEAR(quantile(outliers, 0.25), -1.0, 4 * std::sqrt(0.1875 / n) * 2 * pi) << id;
    EXPECT_NEAR(quantile(outliers, 0.75), 1.0, 4 * std::sqrt(0.1875 / n) * 2 * pi) << id;
    EXPECT_GE(*std::min_element(outliers.begin(), outliers.end()), -1000.0 - 1e-6) << "max(0, .) clips at -1000";
  }
}

TEST(BbobNoisyNoise, OutsideTheRegionTheNoisyValueCarriesTheBoundaryPenalty) {
  // f103: additive noise, so obs - f_true - 1.01e-8 - 100 f_pen is exactly 1000 alpha off the outliers.
  BbobNoisyProblem p(103, 1, 3);
  Eigen::MatrixXd x(3, 1);
  x << 6.0, -7.5, 1.0;  // f_pen = 1 + 6.25
  Eigen::VectorXd obs(1), truth(1);
  noisebench::Rng rng(5);
  int plain = 0;
  for (int k = 0; k < 200; ++k) {
    p.evaluate(x, obs, rng);
    p.evaluate_true(x, truth);
    if (std::abs(obs[0] - truth[0] - kOffset - 100.0 * 7.25 - 10.0) < 1e-9) ++plain;
  }
  EXPECT_GT(plain, 150);
  // evaluate_true is COCO's noise-free value: no penalty in it.
  const noisebench::bbob::Function f1(1, 1, 3);
  EXPECT_EQ(truth[0], f1.value(x.data()));
}

TEST(BbobNoisyNoise, AtTheOptimumCocosRuleAddsTheOffsetAndThe2009RuleReturnsFopt) {
  for (int id : {101, 108, 115}) {
    BbobNoisyProblem coco(id, 1, 4), legacy(id, 1, 4, true);
    Eigen::MatrixXd x = coco.function().x_opt();
    Eigen::VectorXd a(1), b(1), t(1);
    noisebench::Rng r1(3), r2(3);
    coco.evaluate(x, a, r1);
    legacy.evaluate(x, b, r2);
    coco.evaluate_true(x, t);
    EXPECT_EQ(b[0], t[0]) << id;
    if (id != 115) {
      EXPECT_NEAR(a[0] - t[0], kOffset, 1e-12) << id;  // g = 0: only the offset
    }
  }
}

TEST(BbobNoisyNoise, SameSeedSameValuesToTheLastBit) {
  for (int id : {101, 111, 124, 130}) {
    BbobNoisyProblem p(id, 2, 10), q(id, 2, 10);
    Eigen::MatrixXd x = Eigen::MatrixXd::Constant(10, 50, 0.3);
    Eigen::VectorXd a(50), b(50), c(50);
    noisebench::Rng r1(77), r2(77), r3(78);
    p.evaluate(x, a, r1);
    q.evaluate(x, b, r2);
    p.evaluate(x, c, r3);
    EXPECT_EQ(a, b) << id;
    EXPECT_NE(a, c) << id;
  }
}

}  // namespace
