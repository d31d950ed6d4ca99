// OCBA's allocation (ocba.hpp) on hand-made means and variances: the weights
// equal the formula of Chen et al. (2000) computed here by hand, the
// allocation is the sequential procedure of Chen & Lee (2010) including its
// worked example, and the limits (zero variance, ties, maximisation) behave
// as documented in docs/pso.md.
#include "ocba.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace {

using noisebench::Sense;
using noisebench::pso::Ocba;

std::vector<std::int64_t> allocate(const std::vector<double>& m, const std::vector<double>& v,
                                   const std::vector<std::int64_t>& n, std::int64_t delta,
                                   Sense sense = Sense::minimize, std::int64_t* got = nullptr) {
  Ocba ocba(m.size());
  std::vector<std::int64_t> extra(m.size(), -1);
  const std::int64_t g = ocba.allocate(m, v, n, delta, sense, extra);
  if (got != nullptr) *got = g;
  return extra;
}

TEST(Ocba, WeightsAreTheFormulaComputedByHand) {
  // Best b = 0 (mean 1.0). For i != b: N_i / N_j = (s_i / d_i)^2 / (s_j / d_j)^2,
  // i.e. N_i proportional to s_i^2 / d_i^2; N_b = s_b sqrt(sum N_i^2 / s_i^2).
  const std::vector<double> m{1.0, 1.5, 2.0, 3.0}, v{0.5, 0.8, 1.2, 2.0};
  const double n1 = 0.8 / (0.5 * 0.5);                                                          // 3.2
  const double n2 = 1.2 / (1.0 * 1.0);                                                          // 1.2
  const double n3 = 2.0 / (2.0 * 2.0);                                                          // 0.5
  const double nb = std::sqrt(0.5) * std::sqrt(n1 * n1 / 0.8 + n2 * n2 / 1.2 + n3 * n3 / 2.0);  // sqrt(7.0625)
  std::vector<double> w(4);
  EXPECT_EQ(Ocba::weights(m, v, Sense::minimize, w), 0u);
  EXPECT_DOUBLE_EQ(w[1], n1);
  EXPECT_DOUBLE_EQ(w[2], n2);
  EXPECT_DOUBLE_EQ(w[3], n3);
  EXPECT_NEAR(w[0], nb, 1e-12);
  EXPECT_NEAR(w[0], 2.657536453183, 1e-9);
  // The paper's ratio form between two non-best candidates.
  EXPECT_DOUBLE_EQ(w[1] / w[2],
                   (std::sqrt(0.8) / 0.5) * (std::sqrt(0.8) / 0.5) / ((std::sqrt(1.2) / 1.0) * (std::sqrt(1.2) / 1.0)));
}

TEST(Ocba, AllocationIsTheFormulasShareOfTheTotalRoundedDown) {
  // No candidate holds more than its share: each gets floor(T w_i / W) - n_i,
  // T = sum n + delta = 108; the rounding remainder goes to the best.
  const std::vector<double> m{1.0, 1.5, 2.0, 3.0}, v{0.5, 0.8, 1.2, 2.0};
  const std::vector<std::int64_t> n{2, 2, 2, 2};
  std::vector<double> w(4);
  Ocba::weights(m, v, Sense::minimize, w);
  const double total_w = w[0] + w[1] + w[2] + w[3];
  std::vector<std::int64_t> expected(4);
  std::int64_t sum = 0;
  for (int i = 0; i < 4; ++i) {
    expected[i] = static_cast<std::int64_t>(std::floor(108.0 / total_w * w[i])) - 2;
    sum += expected[i];
  }
  expected[0] += 100 - sum;
  EXPECT_EQ(expected, (std::vector<std::int64_t>{37, 43, 15, 5}));  // by hand: 37.98, 45.73, 17.15, 7.15 of 108
  EXPECT_EQ(allocate(m, v, n, 100), expected);
}

TEST(Ocba, ChenAndLeeWorkedExample) {
  // The worked example of Chen & Lee (2010), as quoted in the documentation of
  // the OCBA function of the SPOT R package (R/ocba.R): expected 48 38 11 2 1.
  EXPECT_EQ(allocate({1.2, 2.1, 3.4, 4.87, 6.05}, {3.3, 2.0, 4.5, 5.3, 6.9}, {12, 6, 5, 5, 4}, 100),
            (std::vector<std::int64_t>{48, 38, 11, 2, 1}));
}

TEST(Ocba, CandidatesHoldingMoreThanTheirShareKeepItAndTheRestIsRedistributed) {
  // The best already holds 30 > its share 16 of T = 46; then the third holds
  // 2 > its share 1 of the remaining 16: by hand, 1 8 1 0.
  EXPECT_EQ(allocate({1.0, 1.5, 2.0, 3.0}, {0.5, 0.8, 1.2, 2.0}, {30, 2, 2, 2}, 10),
            (std::vector<std::int64_t>{1, 8, 1, 0}));
}

TEST(Ocba, MaximisationMeasuresGapsFromTheLargestMean) {
  const std::vector<double> v{1.0, 0.3, 2.0, 0.1, 0.5};
  const std::vector<std::int64_t> n{10, 3, 3, 3, 6};
  const auto min = allocate({-5.0, -4.2, -4.0, -1.0, -4.9}, v, n, 20, Sense::minimize);
  const auto max = allocate({5.0, 4.2, 4.0, 1.0, 4.9}, v, n, 20, Sense::maximize);
  EXPECT_EQ(min, (std::vector<std::int64_t>{12, 0, 0, 0, 8}));
  EXPECT_EQ(max, min);
}

TEST(Ocba, ZeroVarianceEverywhereAllocatesNothing) {
  std::int64_t got = -1;
  EXPECT_EQ(allocate({1.0, 2.0, 3.0}, {0.0, 0.0, 0.0}, {2, 2, 2}, 10, Sense::minimize, &got),
            (std::vector<std::int64_t>{0, 0, 0}));
  EXPECT_EQ(got, 0);
}

TEST(Ocba, ZeroVarianceCandidatesGetNothing) {
  // Candidate 2 is known exactly; the others share the increment.
  std::int64_t got = -1;
  const auto a = allocate({1.0, 1.5, 1.2, 3.0}, {1.0, 1.0, 0.0, 1.0}, {2, 2, 2, 2}, 12, Sense::minimize, &got);
  EXPECT_EQ(got, 12);
  EXPECT_EQ(a[2], 0);
  EXPECT_EQ(std::accumulate(a.begin(), a.end(), std::int64_t{0}), 12);
  // A best with zero variance gets nothing either (N_b = s_b * ... = 0): the
  // remainder goes to the heaviest candidate instead.
  const auto b = allocate({1.0, 1.5, 2.0}, {0.0, 1.0, 1.0}, {2, 2, 2}, 7);
  EXPECT_EQ(b[0], 0);
  EXPECT_EQ(b[1] + b[2], 7);
  EXPECT_GT(b[1], b[2]);
}

TEST(Ocba, ExactTiesWithTheBestShareTheIncrement) {
  // Candidates 0 and 2 have the same mean: infinite weight, equal shares, the
  // remainder to the best (lowest index) first.
  EXPECT_EQ(allocate({1.0, 2.0, 1.0}, {1.0, 1.0, 1.0}, {2, 2, 2}, 5), (std::vector<std::int64_t>{3, 0, 2}));
  // A tied best with zero variance: only the uncertain tied one is sampled.
  EXPECT_EQ(allocate({1.0, 2.0, 1.0}, {0.0, 1.0, 1.0}, {2, 2, 2}, 5), (std::vector<std::int64_t>{0, 0, 5}));
}

TEST(Ocba, EveryIncrementIsSpentExactly) {
  const std::vector<double> m{0.3, 0.1, 0.7, 0.2, 0.15, 0.9}, v{0.02, 0.5, 0.1, 0.3, 0.01, 1.0};
  for (std::int64_t delta : {1, 2, 3, 5, 7, 40, 1000}) {
    for (std::int64_t held : {2, 5, 50}) {
      const auto a = allocate(m, v, std::vector<std::int64_t>(6, held), delta);
      EXPECT_EQ(std::accumulate(a.begin(), a.end(), std::int64_t{0}), delta) << delta << " " << held;
      for (auto e : a) EXPECT_GE(e, 0);
    }
  }
  EXPECT_EQ(allocate(m, v, std::vector<std::int64_t>(6, 2), 0), std::vector<std::int64_t>(6, 0));
  EXPECT_EQ(allocate({1.0}, {1.0}, {2}, 4), (std::vector<std::int64_t>{0}));  // one candidate: nothing to decide
}

}  // namespace
