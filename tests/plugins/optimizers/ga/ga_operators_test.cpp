// The GA's selection, variation and survival routines, tested directly
// through the plugin's headers (selection.hpp, operators.hpp).
#include "operators.hpp"
#include "selection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace {

using noisebench::Rng;
using noisebench::Sense;
using noisebench::ga::RouletteWheel;

// Pearson's statistic of observed counts against expected probabilities.
double chi_square(const std::vector<long>& counts, const std::vector<double>& p, long n) {
  double x2 = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double e = p[i] * static_cast<double>(n);
    x2 += (static_cast<double>(counts[i]) - e) * (static_cast<double>(counts[i]) - e) / e;
  }
  return x2;
}

// Upper 0.1% points of the chi-square distribution.
double chi_square_critical_999(std::size_t dof) {
  static const double table[] = {0, 10.83, 13.82, 16.27, 18.47, 20.52, 22.46, 24.32, 26.12, 27.88, 29.59};
  return table[dof];
}

Eigen::VectorXd weights_of(const Eigen::VectorXd& v, Sense sense, double eps) {
  Eigen::VectorXd w(v.size());
  noisebench::ga::roulette_weights(v, sense, eps, w);
  return w;
}

TEST(GaRoulette, MinimisationWeightsOrderNegativeValuesCorrectly) {
  Eigen::VectorXd v(5);
  v << 3.0, -2.0, 7.5, -10.0, 0.0;  // best -10, worst 7.5, spread 17.5
  const Eigen::VectorXd w = weights_of(v, Sense::minimize, 0.01);
  // Smaller value, larger weight: -10 > -2 > 0 > 3 > 7.5.
  EXPECT_GT(w[3], w[1]);
  EXPECT_GT(w[1], w[4]);
  EXPECT_GT(w[4], w[0]);
  EXPECT_GT(w[0], w[2]);
  EXPECT_DOUBLE_EQ(w[2], 0.01);  // the worst keeps epsilon
  EXPECT_DOUBLE_EQ(w[3], 1.01);  // the best: spread / spread + epsilon
  EXPECT_DOUBLE_EQ(w[1], 9.5 / 17.5 + 0.01);
  for (Eigen::Index i = 0; i < w.size(); ++i) EXPECT_GT(w[i], 0.0);
}

TEST(GaRoulette, MaximisationWeightsGrowWithValue) {
  Eigen::VectorXd v(4);
  v << -4.0, -1.0, -8.0, 2.0;
  const Eigen::VectorXd w = weights_of(v, Sense::maximize, 0.05);
  EXPECT_GT(w[3], w[1]);
  EXPECT_GT(w[1], w[0]);
  EXPECT_GT(w[0], w[2]);
  EXPECT_DOUBLE_EQ(w[2], 0.05);
  EXPECT_DOUBLE_EQ(w[0], 4.0 / 10.0 + 0.05);
}

TEST(GaRoulette, WeightsIgnoreShiftAndScaleAndEqualValuesAreUniform) {
  Eigen::VectorXd v(4);
  v << 1.0, 5.0, 2.0, 9.0;
  const Eigen::VectorXd shifted = (v.array() * 1000.0 - 123456.0).matrix();
  const Eigen::VectorXd a = weights_of(v, Sense::minimize, 0.01);
  const Eigen::VectorXd b = weights_of(shifted, Sense::minimize, 0.01);
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12);
  const Eigen::VectorXd flat = weights_of(Eigen::VectorXd::Constant(3, -7.0), Sense::minimize, 0.01);
  EXPECT_EQ(flat, Eigen::VectorXd::Ones(3));
}

TEST(GaRoulette, SelectionFrequenciesMatchWeights) {
  for (const Sense sense : {Sense::minimize, Sense::maximize}) {
    for (const double eps : {0.01, 0.3}) {
      Eigen::VectorXd v(6);
      v << 3.0, -2.0, 7.5, -10.0, 0.0, 1.25;
      RouletteWheel wheel(10);  // capacity larger than the set, as when a run starts partial
      wheel.set(v, sense, eps);
      ASSERT_EQ(wheel.size(), 6);
      const Eigen::VectorXd w = weights_of(v, sense, eps);
      std::vector<double> p(6);
      for (int i = 0; i < 6; ++i) {
        p[i] = w[i] / w.sum();
        EXPECT_NEAR(wheel.probability(i), p[i], 1e-12);
      }
      Rng rng(2005);
      const long n = 200000;
      std::vector<long> counts(6, 0);
      for (long k = 0; k < n; ++k) ++counts[static_cast<std::size_t>(wheel.spin(rng))];
      EXPECT_LT(chi_square(counts, p, n), chi_square_critical_999(5)) << "eps " << eps;
    }
  }
}

TEST(GaTournament, BinaryTournamentFrequenciesMatchRanks) {
  // Distinct values, rank r (0 = best) wins a binary tournament with
  // replacement with probability ((n - r)^2 - (n - r - 1)^2) / n^2.
  Eigen::VectorXd v(5);
  v << 0.5, -3.0, 4.0, 1.0, 2.5;  // ranks: 1, 0, 4, 2, 3
  const int rank[] = {1, 0, 4, 2, 3};
  const double n = 5.0;
  std::vector<double> p(5);
  for (int i = 0; i < 5; ++i) {
    const double r = rank[i];
    p[i] = ((n - r) * (n - r) - (n - r - 1) * (n - r - 1)) / (n * n);
  }
  Rng rng(7);
  const long draws = 100000;
  std::vector<long> counts(5, 0);
  for (long k = 0; k < draws; ++k)
    ++counts[static_cast<std::size_t>(noisebench::ga::tournament(v, Sense::minimize, 2, rng))];
  EXPECT_LT(chi_square(counts, p, draws), chi_square_critical_999(4));
}

TEST(GaSurvival, RankBestKeepsExactlyTheBestWithTiesToTheLaterIndex) {
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Index n = 2 + static_cast<Eigen::Index>(rng.below(40));
    const Eigen::Index keep = 1 + static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n)));
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = static_cast<double>(rng.below(8)) - 4.0;  // many ties
    for (const Sense sense : {Sense::minimize, Sense::maximize}) {
      std::vector<Eigen::Index> order(static_cast<std::size_t>(n) + 3, -1);
      noisebench::ga::rank_best(v, sense, keep, order);
      std::vector<Eigen::Index> expect(static_cast<std::size_t>(n));
      std::iota(expect.begin(), expect.end(), Eigen::Index{0});
      std::stable_sort(expect.begin(), expect.end(), [&](Eigen::Index i, Eigen::Index j) {
        if (v[i] != v[j]) return noisebench::better(sense, v[i], v[j]);
        return i > j;
      });
      for (Eigen::Index s = 0; s < keep; ++s) {
        EXPECT_EQ(order[static_cast<std::size_t>(s)], expect[static_cast<std::size_t>(s)]) << "trial " << trial;
      }
    }
  }
}

TEST(GaCrossover, ChildrenAreRecombinationsOfTheirParents) {
  using noisebench::ga::Crossover;
  const int d = 7;
  Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(d, 1.0, 7.0);
  Eigen::VectorXd b = -a;
  Eigen::VectorXd c1(d), c2(d);
  Rng rng(3);
  for (int k = 0; k < 100; ++k) {
    noisebench::ga::crossover(Crossover::one_point, a, b, c1, c2, rng);
    int cut = 0;
    while (cut < d && c1[cut] == a[cut]) ++cut;
    ASSERT_GE(cut, 1);
    ASSERT_LE(cut, d - 1);
    for (int i = 0; i < d; ++i) {
      EXPECT_EQ(c1[i], i < cut ? a[i] : b[i]);
      EXPECT_EQ(c2[i], i < cut ? b[i] : a[i]);
    }
    noisebench::ga::crossover(Crossover::uniform, a, b, c1, c2, rng);
    for (int i = 0; i < d; ++i) {
      EXPECT_TRUE((c1[i] == a[i] && c2[i] == b[i]) || (c1[i] == b[i] && c2[i] == a[i]));
    }
    noisebench::ga::crossover(Crossover::arithmetic, a, b, c1, c2, rng);
    for (int i = 0; i < d; ++i) {
      EXPECT_NEAR(c1[i] + c2[i], a[i] + b[i], 1e-12);
      EXPECT_LE(std::abs(c1[i]), std::abs(a[i]) + 1e-12);
    }
  }
  // One dimension has no cut point: the children copy the parents.
  Eigen::VectorXd a1(1), b1(1), x1(1), y1(1);
  a1 << 2.0;
  b1 << 5.0;
  noisebench::ga::crossover(Crossover::one_point, a1, b1, x1, y1, rng);
  EXPECT_EQ(x1[0], 2.0);
  EXPECT_EQ(y1[0], 5.0);
}

TEST(GaMutation, AddsBoundedUniformStepsWithTheGivenProbability) {
  Rng rng(5);
  const int d = 1000;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d);
  noisebench::ga::mutate(x, noisebench::ga::Mutation(1.0, 0.5), rng);
  EXPECT_LE(x.cwiseAbs().maxCoeff(), 0.5);
  EXPECT_EQ((x.array() == 0.0).count(), 0);
  x.setZero();
  noisebench::ga::mutate(x, noisebench::ga::Mutation(0.0, 0.5), rng);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(d));
  x.setZero();
  noisebench::ga::mutate(x, noisebench::ga::Mutation(0.05, 0.5), rng);
  const auto changed = (x.array() != 0.0).count();
  EXPECT_GT(changed, 25);  // binomial(1000, 0.05): mean 50, sd 6.9
  EXPECT_LT(changed, 75);
  // pm = 1 mutates every gene.
  Eigen::VectorXd all = Eigen::VectorXd::Zero(50);
  noisebench::ga::mutate(all, noisebench::ga::Mutation(1.0, 0.5), rng);
  EXPECT_EQ((all.array() == 0.0).count(), 0);
  const noisebench::Box box = noisebench::Box::uniform(3, -1.0, 1.0);
  Eigen::VectorXd y(3);
  y << -3.0, 0.25, 9.0;
  noisebench::ga::clamp_to(y, box);
  EXPECT_EQ(y, (Eigen::VectorXd(3) << -1.0, 0.25, 1.0).finished());
}

TEST(GaMutation, GenesMutateIndependentlyWithProbabilityPm) {
  // Every position equally often, and the number of mutated genes per child
  // binomial(D, pm): what independent per-gene Bernoulli trials give.
  const int d = 10;
  const double pm = 0.3;
  const long children = 20000;
  Rng rng(99);
  std::vector<long> per_position(d, 0), per_count(d + 1, 0);
  Eigen::VectorXd x(d);
  for (long c = 0; c < children; ++c) {
    x.setZero();
    noisebench::ga::mutate(x, noisebench::ga::Mutation(pm, 1.0), rng);
    int changed = 0;
    for (int i = 0; i < d; ++i) {
      if (x[i] != 0.0) {
        ++per_position[static_cast<std::size_t>(i)];
        ++changed;
      }
    }
    ++per_count[static_cast<std::size_t>(changed)];
  }
  long mutated = 0;
  for (long n : per_position) mutated += n;
  EXPECT_LT(chi_square(per_position, std::vector<double>(d, 1.0 / d), mutated), chi_square_critical_999(d - 1));
  // Binomial(10, 0.3); counts 7..10 pooled so every expected count is >= 5.
  std::vector<double> p(8, 0.0);
  std::vector<long> observed(8, 0);
  double choose = 1.0;
  for (int k = 0; k <= d; ++k) {
    if (k > 0) choose = choose * (d - k + 1) / k;
    const auto slot = static_cast<std::size_t>(std::min(k, 7));
    p[slot] += choose * std::pow(pm, k) * std::pow(1.0 - pm, d - k);
    observed[slot] += per_count[static_cast<std::size_t>(k)];
  }
  EXPECT_LT(chi_square(observed, p, children), chi_square_critical_999(7));
}

// --- the options for the details the paper does not state -----------------

TEST(GaRoulette, InverseTransformByHand) {
  // Minimising 3, -2, 7.5, -10: best -10, weights 1 / (1 + |v + 10|).
  Eigen::VectorXd v(4), w(4);
  v << 3.0, -2.0, 7.5, -10.0;
  noisebench::ga::inverse_weights(v, Sense::minimize, w);
  EXPECT_DOUBLE_EQ(w[0], 1.0 / 14.0);
  EXPECT_DOUBLE_EQ(w[1], 1.0 / 9.0);
  EXPECT_DOUBLE_EQ(w[2], 1.0 / 18.5);
  EXPECT_DOUBLE_EQ(w[3], 1.0);
  // Maximising the same: best 7.5.
  noisebench::ga::inverse_weights(v, Sense::maximize, w);
  EXPECT_DOUBLE_EQ(w[2], 1.0);
  EXPECT_DOUBLE_EQ(w[3], 1.0 / 18.5);
}

TEST(GaRoulette, RankTransformByHand) {
  // Minimising 3, -2, 7.5, -10, -2: ranks (best first) 3, 1 and 4 tied at -2
  // (lower index first), 0, 2 -> weights 5 - rank.
  Eigen::VectorXd v(5), w(5);
  v << 3.0, -2.0, 7.5, -10.0, -2.0;
  std::vector<Eigen::Index> order(5);
  noisebench::ga::rank_weights(v, Sense::minimize, order, w);
  EXPECT_EQ(w, (Eigen::VectorXd(5) << 2, 4, 1, 5, 3).finished());
  RouletteWheel wheel(5);
  wheel.set(v, Sense::minimize, 0.01, noisebench::ga::RouletteTransform::rank);
  EXPECT_DOUBLE_EQ(wheel.probability(3), 5.0 / 15.0);
  EXPECT_DOUBLE_EQ(wheel.probability(2), 1.0 / 15.0);
  // The scaled default is still what set() without a transform gives.
  RouletteWheel plain(5);
  plain.set(v, Sense::minimize, 0.01);
  EXPECT_DOUBLE_EQ(plain.probability(2), 0.01 / (1.01 + 0.01 + (17.5 - 13.0) / 17.5 + 0.01 + 2 * (9.5 / 17.5 + 0.01)));
}

TEST(GaMutation, PerIndividualPerturbsEveryGeneOfAMutatedChild) {
  // pm = 0.3: about 30% of children change, and a changed child has every gene changed.
  const noisebench::ga::Mutation m(0.3, 0.5, noisebench::ga::MutationScheme::per_individual);
  Rng rng(5);
  int mutated = 0;
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
    noisebench::ga::mutate(x, m, rng);
    const auto changed = (x.array() != 0.0).count();
    EXPECT_TRUE(changed == 0 || changed == 6) << changed;
    if (changed == 6) ++mutated;
    EXPECT_LE(x.cwiseAbs().maxCoeff(), 0.5);
  }
  EXPECT_NEAR(mutated / static_cast<double>(trials), 0.3, 0.015);
}

TEST(GaMutation, OneGenePerturbsExactlyOneGeneOfAMutatedChild) {
  const noisebench::ga::Mutation m(0.5, 0.25, noisebench::ga::MutationScheme::one_gene);
  Rng rng(6);
  std::vector<long> per_gene(4, 0);
  int mutated = 0;
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
    noisebench::ga::mutate(x, m, rng);
    const auto changed = (x.array() != 0.0).count();
    ASSERT_LE(changed, 1);
    if (changed == 1) {
      ++mutated;
      Eigen::Index i = 0;
      x.cwiseAbs().maxCoeff(&i);
      ++per_gene[static_cast<std::size_t>(i)];
    }
  }
  EXPECT_NEAR(mutated / static_cast<double>(trials), 0.5, 0.02);
  // The gene is uniform among the four.
  EXPECT_LT(chi_square(per_gene, {0.25, 0.25, 0.25, 0.25}, mutated), chi_square_critical_999(3));
}

TEST(GaMutation, PerGeneIsTheDefaultAndUnchanged) {
  // The same stream gives the same child with the default scheme and with
  // per_gene named explicitly.
  const noisebench::ga::Mutation a(0.2, 0.5), b(0.2, 0.5, noisebench::ga::MutationScheme::per_gene);
  Rng r1(9), r2(9);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(30), y = Eigen::VectorXd::Zero(30);
  noisebench::ga::mutate(x, a, r1);
  noisebench::ga::mutate(y, b, r2);
  EXPECT_EQ(x, y);
  EXPECT_GT((x.array() != 0.0).count(), 1);
  EXPECT_LT((x.array() != 0.0).count(), 30);
}

}  // namespace
