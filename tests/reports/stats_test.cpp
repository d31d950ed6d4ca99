// Mann-Whitney U and Holm against reference values.
//
// Reference values: the "males/females" sample is SciPy's documented example
// (scipy.stats.mannwhitneyu: U = 17, exact p = 0.1111111111111111, asymptotic
// p = 0.11134688653314041). The others were computed independently of this
// code: exact p by enumerating every split of the pooled sample into groups of
// sizes n1 and n2 (C(11, 5) = 462 splits for "shift"), normal p by SciPy's
// formula z = (max(U1, U2) - n1 n2 / 2 - 1/2) / sqrt(n1 n2 / 12 ((n + 1) -
// sum(t^3 - t) / (n (n - 1)))), p = erfc(z / sqrt 2).
#include <noisebench/reports/stats.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace noisebench::reports;

namespace {

const std::vector<double> kMales{19, 22, 16, 29, 24};
const std::vector<double> kFemales{20, 11, 17, 12};

}  // namespace

TEST(MannWhitney, ScipyDocumentedExampleExact) {
  const auto r = mann_whitney(kMales, kFemales);
  EXPECT_EQ(r.method, MannWhitneyMethod::exact);
  EXPECT_DOUBLE_EQ(r.u, 17.0);
  EXPECT_NEAR(r.p, 0.1111111111111111, 1e-14);
  EXPECT_FALSE(r.ties);
}

TEST(MannWhitney, ScipyDocumentedExampleAsymptotic) {
  const auto r = mann_whitney(kMales, kFemales, MannWhitneyMode::normal);
  EXPECT_EQ(r.method, MannWhitneyMethod::normal);
  EXPECT_NEAR(r.p, 0.11134688653314041, 1e-12);
}

TEST(MannWhitney, ExactByEnumeration) {
  // U = 7 of 30 pairs; 2 * P(U <= 7) = 82 / 462.
  const auto r = mann_whitney({1.1, 2.5, 3.7, 4.2, 8.0}, {2.0, 5.1, 6.3, 7.7, 9.4, 10.2});
  EXPECT_EQ(r.method, MannWhitneyMethod::exact);
  EXPECT_DOUBLE_EQ(r.u, 7.0);
  EXPECT_NEAR(r.p, 0.1774891774891775, 1e-14);
  // Complete separation of 3 and 3: 2 / C(6, 3).
  const auto s = mann_whitney({1, 2, 3}, {4, 5, 6});
  EXPECT_DOUBLE_EQ(s.u, 0.0);
  EXPECT_NEAR(s.p, 0.1, 1e-15);
  // Symmetric in the order of the samples.
  EXPECT_NEAR(mann_whitney({4, 5, 6}, {1, 2, 3}).p, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(mann_whitney({4, 5, 6}, {1, 2, 3}).u, 9.0);
}

TEST(MannWhitney, ExactDistributionSumsToOne) {
  // P(U <= max) = 1 and the two-sided p of the median U is 1.
  EXPECT_DOUBLE_EQ(mann_whitney_exact_p(0, 20, 20) * 0.5 * 137846528820.0, 1.0);
  EXPECT_DOUBLE_EQ(mann_whitney_exact_p(200, 20, 20), 1.0);
}

TEST(MannWhitney, TiesUseTheTieCorrectedNormalApproximation) {
  const auto r = mann_whitney({1, 2, 2, 3, 3, 3, 4}, {3, 4, 4, 5, 5, 6, 7, 7});
  EXPECT_TRUE(r.ties);
  EXPECT_EQ(r.method, MannWhitneyMethod::normal);
  EXPECT_DOUBLE_EQ(r.u, 3.5);
  EXPECT_NEAR(r.p, 0.0047933487461854643, 1e-12);
  EXPECT_THROW(mann_whitney({1, 2, 2}, {2, 3}, MannWhitneyMode::exact), std::invalid_argument);
}

TEST(MannWhitney, LargeSamplesUseTheNormalApproximation) {
  std::vector<double> x, y;
  for (int i = 0; i < 25; ++i) x.push_back((i * 37) % 101 + 0.5);
  for (int i = 0; i < 22; ++i) y.push_back((i * 53) % 97 + 10.25);
  const auto r = mann_whitney(x, y);
  EXPECT_EQ(r.method, MannWhitneyMethod::normal);
  EXPECT_DOUBLE_EQ(r.u, 242.0);
  EXPECT_NEAR(r.p, 0.48837084853161039, 1e-12);
}

TEST(MannWhitney, DegenerateInputs) {
  EXPECT_DOUBLE_EQ(mann_whitney({}, {1, 2}).p, 1.0);
  EXPECT_DOUBLE_EQ(mann_whitney({3, 3, 3}, {3, 3}).p, 1.0);  // all tied: zero variance
  EXPECT_THROW(mann_whitney({1, NAN}, {2}), std::invalid_argument);
}

TEST(Holm, StepDownAdjustment) {
  // Sorted: 0.005*4 = 0.02, 0.01*3 = 0.03, 0.03*2 = 0.06, 0.04*1 = 0.04 -> 0.06 (monotone).
  const auto a = holm({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(a.size(), 4u);
  EXPECT_NEAR(a[0], 0.03, 1e-15);
  EXPECT_NEAR(a[1], 0.06, 1e-15);
  EXPECT_NEAR(a[2], 0.06, 1e-15);
  EXPECT_NEAR(a[3], 0.02, 1e-15);
  const auto b = holm({0.5, 0.9});
  EXPECT_DOUBLE_EQ(b[0], 1.0);  // capped at 1
  EXPECT_DOUBLE_EQ(b[1], 1.0);
  EXPECT_TRUE(holm({}).empty());
}

TEST(Ranks, TiesShareTheMeanRank) {
  const auto r = average_ranks({3.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(r, (std::vector<double>{3.5, 1.0, 3.5, 2.0}));
}
