// Sample moments and quantiles of gaussian, multiplicative, student_t and
// outlier against their theory: 1e5 fixed-seed draws on a constant value.
#include "noise_support.hpp"

using namespace noise_test;
using nlohmann::json;

namespace {

constexpr double kN = 1e5;

TEST(Gaussian, MomentsAndQuantilesMatchNormal) {
  auto m = make("gaussian", {{"sigma", 2.0}});
  const Eigen::VectorXd v = observe(*m, 10.0);
  EXPECT_NEAR(mean(v), 10.0, 5 * 2.0 / std::sqrt(kN));
  EXPECT_NEAR(variance(v), 4.0, 0.03 * 4.0);
  EXPECT_NEAR(quantile(v, 0.5), 10.0, 0.03);
  // N(0,1) quantile 0.975 is 1.95996.
  EXPECT_NEAR(quantile(v, 0.975), 10.0 + 2.0 * 1.959964, 0.06);
  EXPECT_NEAR(quantile(v, 0.025), 10.0 - 2.0 * 1.959964, 0.06);
}

TEST(Multiplicative, VarianceIsFSquaredSigmaSquared) {
  const double f = 3.0, sigma = 0.2;
  auto m = make("multiplicative", {{"sigma", sigma}});
  const Eigen::VectorXd v = observe(*m, f);
  EXPECT_NEAR(mean(v), f, 5 * f * sigma / std::sqrt(kN));
  EXPECT_NEAR(variance(v), f * f * sigma * sigma, 0.03 * f * f * sigma * sigma);
  EXPECT_NEAR(quantile(v, 0.975), f * (1 + sigma * 1.959964), 0.02);
}

TEST(Multiplicative, NegativeValuesScaleByTheirMagnitude) {
  auto m = make("multiplicative", {{"sigma", 0.5}});
  const Eigen::VectorXd v = observe(*m, -4.0);
  EXPECT_NEAR(variance(v), 16.0 * 0.25, 0.03 * 4.0);
  const Eigen::VectorXd zero = observe(*m, 0.0, 1000);
  EXPECT_TRUE((zero.array() == 0.0).all()) << "a zero value has no relative error";
}

TEST(StudentT, VarianceIsNuOverNuMinusTwo) {
  for (double nu : {5.0, 10.0}) {
    auto m = make("student_t", {{"nu", nu}, {"scale", 1.0}});
    const Eigen::VectorXd v = observe(*m, 0.0);
    const double theory = nu / (nu - 2.0);
    EXPECT_NEAR(mean(v), 0.0, 5 * std::sqrt(theory / kN)) << "nu " << nu;
    EXPECT_NEAR(variance(v), theory, 0.06 * theory) << "nu " << nu;
    EXPECT_NEAR(quantile(v, 0.5), 0.0, 0.02) << "nu " << nu;
  }
}

TEST(StudentT, QuantilesAreHeavierThanNormal) {
  // t(5) upper 0.95 quantile 2.015, 0.99 quantile 3.365.
  auto m = make("student_t", {{"nu", 5.0}, {"scale", 2.0}});
  const Eigen::VectorXd v = observe(*m, 1.0);
  EXPECT_NEAR(quantile(v, 0.95), 1.0 + 2.0 * 2.015, 0.1);
  EXPECT_NEAR(quantile(v, 0.99), 1.0 + 2.0 * 3.365, 0.25);
  EXPECT_NEAR(quantile(v, 0.05), 1.0 - 2.0 * 2.015, 0.1);
}

TEST(StudentT, UnitVarianceMakesScaleTheStandardDeviation) {
  auto m = make("student_t", {{"nu", 6.0}, {"scale", 3.0}, {"unit_variance", true}});
  const Eigen::VectorXd v = observe(*m, 0.0);
  EXPECT_NEAR(variance(v), 9.0, 0.05 * 9.0);
}

TEST(StudentT, NuOneIsCauchy) {
  // No variance; the quartiles of a standard Cauchy are -1 and 1.
  auto m = make("student_t", {{"nu", 1.0}, {"scale", 1.0}});
  const Eigen::VectorXd v = observe(*m, 0.0);
  EXPECT_NEAR(quantile(v, 0.75), 1.0, 0.03);
  EXPECT_NEAR(quantile(v, 0.25), -1.0, 0.03);
}

TEST(Outlier, RateIsPAndOutliersTakeTheBadValue) {
  const double p = 0.1;
  auto m = make("outlier", {{"p", p}, {"value", 500.0}});
  const Eigen::VectorXd v = observe(*m, 2.0);
  EXPECT_NEAR(fraction(v, [](double y) { return y == 500.0; }), p, rate_tolerance(p));
  EXPECT_DOUBLE_EQ(fraction(v, [](double y) { return y == 500.0 || y == 2.0; }), 1.0);
}

TEST(Outlier, DefaultBadValueFollowsTheSense) {
  auto min = make("outlier", {{"p", 0.3}}, info(3));
  const Eigen::VectorXd vmin = observe(*min, 5.0);
  EXPECT_NEAR(fraction(vmin, [](double y) { return y == 1e6; }), 0.3, rate_tolerance(0.3));

  auto max = make("outlier", {{"p", 0.3}}, info(3, std::nullopt, noisebench::Sense::maximize));
  const Eigen::VectorXd vmax = observe(*max, 0.8);
  EXPECT_NEAR(fraction(vmax, [](double y) { return y == 0.0; }), 0.3, rate_tolerance(0.3));
  EXPECT_DOUBLE_EQ(fraction(vmax, [](double y) { return y == 0.0 || y == 0.8; }), 1.0);
}

TEST(Outlier, ShiftModeMovesTowardsTheBadValue) {
  auto m = make("outlier", {{"p", 0.2}, {"mode", "shift"}, {"weight", 0.25}, {"value", 0.0}},
                info(3, std::nullopt, noisebench::Sense::maximize));
  const Eigen::VectorXd v = observe(*m, 0.8);
  EXPECT_NEAR(fraction(v, [](double y) { return y == 0.8 + 0.25 * (0.0 - 0.8); }), 0.2, rate_tolerance(0.2));
}

TEST(Outlier, NeverMakesAValueLookBetter) {
  // Minimising with a bad value of 100: a true 1000 is already worse, so it stays.
  auto m = make("outlier", {{"p", 1.0}, {"value", 100.0}});
  EXPECT_TRUE((observe(*m, 1000.0, 100).array() == 1000.0).all());
  EXPECT_TRUE((observe(*m, 10.0, 100).array() == 100.0).all());
}

TEST(Outlier, PEqualOneHitsEveryValueWithoutDrawing) {
  auto m = make("outlier", {{"p", 1.0}, {"value", 7.0}});
  noisebench::Rng rng(3), fresh(3);
  Eigen::MatrixXd x(1, 4);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(4, 1.0);
  m->apply(x, v, rng);
  EXPECT_TRUE((v.array() == 7.0).all());
  EXPECT_EQ(rng.next_u64(), fresh.next_u64());
}

}  // namespace
